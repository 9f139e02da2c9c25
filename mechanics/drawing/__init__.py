"""Pictures of the models' answers (SVG panels, spatial boxes, atlas heat maps); imports the models, never the reverse."""
