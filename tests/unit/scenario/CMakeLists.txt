# tests for scenario (owner adds targets here)
