Shader "Broken/NoProgram" {
    SubShader {
        Pass {
            Cull Back
        }
    }
}
