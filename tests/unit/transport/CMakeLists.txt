# transport tests (owner: transport helper)
