# tests for pipeline/ (ades_add_test calls)
