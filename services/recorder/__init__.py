"""Recorder service: every message on w2w/** into an MCAP file, a new file per run."""
