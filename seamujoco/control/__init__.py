"""Control systems, separate from the plant: DP reference model, wave filter, PID, thrust
allocation. In NED at their boundary (Fossen: eta = [N, E, psi], nu = [u, v, r])."""
