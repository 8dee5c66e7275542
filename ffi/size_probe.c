/* Prints the C sizes and alignments of the structs Rust shares with Embree, for the build's layout asserts. */
#include <stdio.h>
#include "veach_embree.h"

int main(void) {
    printf("pub const RTC_RAY: usize = %zu;\n", sizeof(struct RTCRay));
    printf("pub const RTC_HIT: usize = %zu;\n", sizeof(struct RTCHit));
    printf("pub const RTC_RAY_HIT: usize = %zu;\n", sizeof(struct RTCRayHit));
    printf("pub const RTC_RAY_HIT8: usize = %zu;\n", sizeof(struct RTCRayHit8));
    printf("pub const RTC_RAY_HIT16: usize = %zu;\n", sizeof(struct RTCRayHit16));
    printf("pub const RTC_RAY_ALIGN: usize = %zu;\n", _Alignof(struct RTCRay));
    printf("pub const RTC_HIT_ALIGN: usize = %zu;\n", _Alignof(struct RTCHit));
    printf("pub const RTC_RAY_HIT_ALIGN: usize = %zu;\n", _Alignof(struct RTCRayHit));
    printf("pub const RTC_RAY_HIT8_ALIGN: usize = %zu;\n", _Alignof(struct RTCRayHit8));
    printf("pub const RTC_RAY_HIT16_ALIGN: usize = %zu;\n", _Alignof(struct RTCRayHit16));
    return 0;
}
