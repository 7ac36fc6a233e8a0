# tests for sim/ (ades_add_test calls)
