"""One module per endpoint family, each defining `router`; service/routers.py lists the ones the app mounts."""
