# tests for run (owner adds targets here)
