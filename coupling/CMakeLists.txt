# coupling: filled by the surface-coupling and FE2 issues
