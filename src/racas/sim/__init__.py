"""Bundled simulated worlds and environments reproducing the paper's settings."""
