Shader "Broken/NoPass" {
    SubShader {
        Tags { "Queue" = "Geometry" }
        Cull Back
    }
}
