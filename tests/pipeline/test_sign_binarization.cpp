// Tests for Eq. 4.1 / 4.3 binarization and its options.
#include <gtest/gtest.h>
