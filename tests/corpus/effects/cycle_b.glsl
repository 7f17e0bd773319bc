// Includes cycle_a.glsl, which includes this file: a cycle.
#include "cycle_a.glsl"
float fromB() { return 2.0; }
