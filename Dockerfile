# The image runs the README's commands: install the project, serve it.
FROM python:3.11-slim
WORKDIR /app
COPY . /app
RUN python3 -m venv .venv && .venv/bin/pip install --no-cache-dir -e .
# derive once what requests would otherwise derive (as scripts/venv does): kept in /root/.cache/orbeq in the image
RUN .venv/bin/python -m mechanics.warm
# the project's bytecode, as scripts/venv writes it (an editable install gets none)
RUN .venv/bin/python -m compileall -q groebner homotopy mechanics schemas service orbeq
EXPOSE 8000
CMD [".venv/bin/orbeq", "serve", "--host", "0.0.0.0", "--port", "8000"]
