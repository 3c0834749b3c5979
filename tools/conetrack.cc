// The conetrack command table (placeholder until commands arrive).
#include "conetrack/core/data_path.h"
#include <cstdio>
int main() { std::printf("conetrack %s\n", conetrack::Version()); return 0; }
