// Includes cycle_b.glsl, which includes this file again.
#include "cycle_b.glsl"
float fromA() { return 1.0; }
