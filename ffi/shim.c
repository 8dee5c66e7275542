/* Embree's inline functions and the 3-vs-4 call differences, in one place. */
#include "veach_embree.h"

#if defined(__x86_64__) || defined(__i386__)
#include <pmmintrin.h>
#include <xmmintrin.h>
#endif

#if RTC_VERSION_MAJOR >= 4

void veach_intersect1(RTCScene scene, struct RTCRayHit *rayhit) { rtcIntersect1(scene, rayhit, NULL); }
void veach_occluded1(RTCScene scene, struct RTCRay *ray) { rtcOccluded1(scene, ray, NULL); }
/* Arguments that tell Embree whether a packet's rays are coherent (camera rays). */
#define VEACH_ARGUMENTS(kind, name, coherent)                                    \
    struct RTC##kind##Arguments name;                                            \
    rtcInit##kind##Arguments(&name);                                             \
    name.flags = (coherent) ? RTC_RAY_QUERY_FLAG_COHERENT : RTC_RAY_QUERY_FLAG_INCOHERENT

void veach_intersect8(const int *valid, RTCScene scene, struct RTCRayHit8 *rayhit, int coherent) { VEACH_ARGUMENTS(Intersect, args, coherent); rtcIntersect8(valid, scene, rayhit, &args); }
void veach_occluded8(const int *valid, RTCScene scene, struct RTCRay8 *ray, int coherent) { VEACH_ARGUMENTS(Occluded, args, coherent); rtcOccluded8(valid, scene, ray, &args); }
void veach_intersect16(const int *valid, RTCScene scene, struct RTCRayHit16 *rayhit, int coherent) { VEACH_ARGUMENTS(Intersect, args, coherent); rtcIntersect16(valid, scene, rayhit, &args); }
void veach_occluded16(const int *valid, RTCScene scene, struct RTCRay16 *ray, int coherent) { VEACH_ARGUMENTS(Occluded, args, coherent); rtcOccluded16(valid, scene, ray, &args); }
int veach_intersect_stream(RTCScene scene, struct RTCRayHit *rayhits, unsigned int count) { return 0; }
int veach_occluded_stream(RTCScene scene, struct RTCRay *rays, unsigned int count) { return 0; }

#else

#define VEACH_CONTEXT(name, coherent)                                            \
    struct RTCIntersectContext name;                                             \
    rtcInitIntersectContext(&name);                                              \
    name.flags = (coherent) ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT

void veach_intersect1(RTCScene scene, struct RTCRayHit *rayhit) { VEACH_CONTEXT(ctx, 0); rtcIntersect1(scene, &ctx, rayhit); }
void veach_occluded1(RTCScene scene, struct RTCRay *ray) { VEACH_CONTEXT(ctx, 0); rtcOccluded1(scene, &ctx, ray); }
void veach_intersect8(const int *valid, RTCScene scene, struct RTCRayHit8 *rayhit, int coherent) { VEACH_CONTEXT(ctx, coherent); rtcIntersect8(valid, scene, &ctx, rayhit); }
void veach_occluded8(const int *valid, RTCScene scene, struct RTCRay8 *ray, int coherent) { VEACH_CONTEXT(ctx, coherent); rtcOccluded8(valid, scene, &ctx, ray); }
void veach_intersect16(const int *valid, RTCScene scene, struct RTCRayHit16 *rayhit, int coherent) { VEACH_CONTEXT(ctx, coherent); rtcIntersect16(valid, scene, &ctx, rayhit); }
void veach_occluded16(const int *valid, RTCScene scene, struct RTCRay16 *ray, int coherent) { VEACH_CONTEXT(ctx, coherent); rtcOccluded16(valid, scene, &ctx, ray); }
int veach_intersect_stream(RTCScene scene, struct RTCRayHit *rayhits, unsigned int count) { VEACH_CONTEXT(ctx, 0); rtcIntersect1M(scene, &ctx, rayhits, count, sizeof(struct RTCRayHit)); return 1; }
int veach_occluded_stream(RTCScene scene, struct RTCRay *rays, unsigned int count) { VEACH_CONTEXT(ctx, 0); rtcOccluded1M(scene, &ctx, rays, count, sizeof(struct RTCRay)); return 1; }

#endif

void veach_set_scene_flags(RTCScene scene, unsigned int flags) { rtcSetSceneFlags(scene, (enum RTCSceneFlags)flags); }

void veach_enable_flush_to_zero(void) {
#if defined(__x86_64__) || defined(__i386__)
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
#endif
}
