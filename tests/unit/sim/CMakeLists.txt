# tests for sim (owner adds targets here)
