/* Embree's inline functions and the 3-vs-4 call differences, in one place. */
#include "veach_embree.h"

#if defined(__x86_64__) || defined(__i386__)
#include <pmmintrin.h>
#include <xmmintrin.h>
#endif

#if RTC_VERSION_MAJOR >= 4

void veach_intersect1(RTCScene scene, struct RTCRayHit *rayhit) { rtcIntersect1(scene, rayhit, NULL); }
void veach_occluded1(RTCScene scene, struct RTCRay *ray) { rtcOccluded1(scene, ray, NULL); }
void veach_intersect8(const int *valid, RTCScene scene, struct RTCRayHit8 *rayhit) { rtcIntersect8(valid, scene, rayhit, NULL); }
void veach_occluded8(const int *valid, RTCScene scene, struct RTCRay8 *ray) { rtcOccluded8(valid, scene, ray, NULL); }
void veach_intersect16(const int *valid, RTCScene scene, struct RTCRayHit16 *rayhit) { rtcIntersect16(valid, scene, rayhit, NULL); }
void veach_occluded16(const int *valid, RTCScene scene, struct RTCRay16 *ray) { rtcOccluded16(valid, scene, ray, NULL); }

#else

#define VEACH_CONTEXT(name)             \
    struct RTCIntersectContext name;    \
    rtcInitIntersectContext(&name)

void veach_intersect1(RTCScene scene, struct RTCRayHit *rayhit) { VEACH_CONTEXT(ctx); rtcIntersect1(scene, &ctx, rayhit); }
void veach_occluded1(RTCScene scene, struct RTCRay *ray) { VEACH_CONTEXT(ctx); rtcOccluded1(scene, &ctx, ray); }
void veach_intersect8(const int *valid, RTCScene scene, struct RTCRayHit8 *rayhit) { VEACH_CONTEXT(ctx); rtcIntersect8(valid, scene, &ctx, rayhit); }
void veach_occluded8(const int *valid, RTCScene scene, struct RTCRay8 *ray) { VEACH_CONTEXT(ctx); rtcOccluded8(valid, scene, &ctx, ray); }
void veach_intersect16(const int *valid, RTCScene scene, struct RTCRayHit16 *rayhit) { VEACH_CONTEXT(ctx); rtcIntersect16(valid, scene, &ctx, rayhit); }
void veach_occluded16(const int *valid, RTCScene scene, struct RTCRay16 *ray) { VEACH_CONTEXT(ctx); rtcOccluded16(valid, scene, &ctx, ray); }

#endif

void veach_enable_flush_to_zero(void) {
#if defined(__x86_64__) || defined(__i386__)
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
#endif
}
