"""Polynomial systems over Q in, certified real solutions out. Knows no mechanics."""
