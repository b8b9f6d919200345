# Clients of a running granflowd (DESIGN.md §1): granctl, the operator's tool.
add_subdirectory(granctl)
