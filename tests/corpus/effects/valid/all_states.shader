// Every render state and value, lower- and upper-case keywords, two SubShaders.
shader "Test/AllStates" {
    SubShader {
        tags { "Queue" = "Transparent+1" "Custom" = "kept as written" }
        BLEND SrcAlpha OneMinusSrcAlpha
        cull front
        ZTEST greater
        ColorMask RGB
        Offset -1, -2.5
        Pass {
            Name "Inherits"
            GLSLPROGRAM
#ifdef VERTEX
void main() {}
#endif
#ifdef FRAGMENT
void main() {}
#endif
            ENDGLSL
        }
        Pass {
            Name "Overrides"
            Tags { "LightMode" = "shadowcaster" }
            Blend Off
            Cull Off
            ZWrite Off
            ZTest Always
            ColorMask 0
            Offset 0, 0
            GLSLPROGRAM
#ifdef VERTEX
void main() {}
#endif
#ifdef FRAGMENT
void main() {}
#endif
            ENDGLSL
        }
    }
    SubShader {
        Blend DstColor Zero
        ZTest Less
        Pass {
            Tags { "LightMode" = "Always" "Queue" = "Overlay-10" }
            Blend OneMinusDstColor DstAlpha
            ZTest Equal
            ColorMask A
            GLSLPROGRAM
#ifdef VERTEX
void main() {}
#endif
#ifdef FRAGMENT
void main() {}
#endif
            ENDGLSL
        }
        Pass {
            Blend SrcColor OneMinusSrcColor
            ZTest GEqual
            ColorMask rgba
            GLSLPROGRAM
#ifdef VERTEX
void main() {}
#endif
#ifdef FRAGMENT
void main() {}
#endif
            ENDGLSL
        }
        Pass {
            Blend OneMinusDstAlpha One
            ZTest NotEqual
            GLSLPROGRAM
#ifdef VERTEX
void main() {}
#endif
#ifdef FRAGMENT
void main() {}
#endif
            ENDGLSL
        }
        Pass {
            ZTest Never
            GLSLPROGRAM
#ifdef VERTEX
void main() {}
#endif
#ifdef FRAGMENT
void main() {}
#endif
            ENDGLSL
        }
    }
    Fallback Off
}
