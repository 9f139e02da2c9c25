"""Bodies and how they lie: parameters, orientations, quaternions, interpenetration; may import numbers."""
