#pragma once
// SeededRandom is shared by the model module (specificity samples) and synth: it lives in
// pcl/mlwave/common/seeded_random.h; this header stays for the includes that name it here.

#include <pcl/mlwave/common/seeded_random.h>
