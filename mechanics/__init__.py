"""The mechanics: models that turn physical parameters into polynomial systems and judge stability."""
