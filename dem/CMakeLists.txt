# the dem library: see DESIGN.md §2
