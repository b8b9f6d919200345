# Clients of a running granflowd (DESIGN.md §1): granctl, the operator's tool;
# granreplay, which replays recorded sessions onto the same topics; granview,
# the browser dashboard.
add_subdirectory(granctl)
add_subdirectory(granreplay)
add_subdirectory(granview)
