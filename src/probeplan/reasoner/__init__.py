"""reasoner stage."""
