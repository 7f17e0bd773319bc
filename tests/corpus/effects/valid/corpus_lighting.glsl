// Shared by the valid test shaders; included from the shader's own folder.
#pragma multi_compile_vertex _ SKINNED
vec4 ambient() { return vec4(0.1); }
float attenuation() { return 1.0; }
