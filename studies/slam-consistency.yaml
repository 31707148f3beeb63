name: slam-consistency
description: "EKF-SLAM consistency over 50 seeds: pose NEES and RMSE with known and nearest-neighbour association"
scenario: paper-fig6
seeds: 50
parameters:
  leader.slam.association: [known, nearest]
keep_runs: failed
