import boat_gym._taichi  # noqa: F401  (Taichi's banner to stderr)
