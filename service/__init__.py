"""The service: FastAPI application, command-line interface, jobs."""
