name: comms-latency
description: "Formation quality against the latency of the leader's broadcast (0 to 0.8 s, 10 Hz, 30 % loss), 5 seeds each"
scenario: comms-degraded
seeds: 5
parameters:
  communication.latency: [0.0, 0.05, 0.1, 0.2, 0.4, 0.8]
keep_runs: failed
