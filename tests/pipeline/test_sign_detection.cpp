// Placeholder: tests are being written (issue 4).
#include <gtest/gtest.h>
