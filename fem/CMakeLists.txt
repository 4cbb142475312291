# the fem library: see DESIGN.md §3
