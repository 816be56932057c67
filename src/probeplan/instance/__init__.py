"""instance stage."""
