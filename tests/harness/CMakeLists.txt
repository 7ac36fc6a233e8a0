# tests for harness/ (ades_add_test calls)
