# adapters (owner: transport helper)
