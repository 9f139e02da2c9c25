"""orbeq for Python programs: `orbeq.client.Client` talks to a running orbeq service over HTTP."""
