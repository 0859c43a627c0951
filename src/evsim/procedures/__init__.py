"""Test procedures: the paper's NEDC and EPA calculations and its result tables."""
