# wire types (owner: transport helper)
