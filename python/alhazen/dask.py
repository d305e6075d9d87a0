"""alhazen.dask — placeholder."""
