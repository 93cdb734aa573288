"""Below the life that fills a run: typed experiment configuration (TOML), the SQLite run store."""
