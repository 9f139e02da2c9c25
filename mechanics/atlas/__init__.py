"""Parameter atlases: equilibria counted over a grid of one or two parameters, boundaries bisected and named."""
