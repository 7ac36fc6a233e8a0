# tests for renderer/ (ades_add_test calls)
