"""Tests of the Gymnasium adapter and the Blackjack-42 environment."""
