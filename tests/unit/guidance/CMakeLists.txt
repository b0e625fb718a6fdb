# tests for guidance (owner adds targets here)
