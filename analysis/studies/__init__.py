"""Basin studies: outcomes over many starts, parameters and noise seeds, chunked and resumable."""
