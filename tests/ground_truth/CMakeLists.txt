# tests for ground_truth/ (ades_add_test calls)
