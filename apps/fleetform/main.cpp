// fleetform command-line program (placeholder until the simulation is wired).
int main() { return 0; }
