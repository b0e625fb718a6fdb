schema_version: 1
name: minimal
