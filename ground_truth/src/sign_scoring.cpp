// Placeholder: sign scoring (issue 4) is being written.
#include "ades/ground_truth/sign_scoring.hpp"
