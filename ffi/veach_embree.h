/* The one header bindgen reads: the Embree that was found, plus veach's shim.
 * Every Embree 3 vs 4 difference is behind these functions (see shim.c). */
#ifndef VEACH_EMBREE_H
#define VEACH_EMBREE_H

#if VEACH_EMBREE_MAJOR == 4
#include <embree4/rtcore.h>
#else
#include <embree3/rtcore.h>
#endif

/* Closest hit and any hit for one ray, default context / arguments. */
void veach_intersect1(RTCScene scene, struct RTCRayHit *rayhit);
void veach_occluded1(RTCScene scene, struct RTCRay *ray);

/* Packets; `valid` holds -1 (active) or 0 per lane, aligned to the packet size.
 * `coherent` (0 or 1) tells Embree the lanes' rays are coherent, as camera rays are. */
void veach_intersect8(const int *valid, RTCScene scene, struct RTCRayHit8 *rayhit, int coherent);
void veach_occluded8(const int *valid, RTCScene scene, struct RTCRay8 *ray, int coherent);
void veach_intersect16(const int *valid, RTCScene scene, struct RTCRayHit16 *rayhit, int coherent);
void veach_occluded16(const int *valid, RTCScene scene, struct RTCRay16 *ray, int coherent);

/* Streams of single rays, Embree 3's stream API (rtcIntersect1M, rtcOccluded1M), measured by
 * bench-rays. Embree 4 has no stream API: these return 0 there and trace nothing, 1 otherwise. */
int veach_intersect_stream(RTCScene scene, struct RTCRayHit *rayhits, unsigned int count);
int veach_occluded_stream(RTCScene scene, struct RTCRay *rays, unsigned int count);

/* Scene flags as a bit set (the bindings see RTCSceneFlags as an enum of single flags). */
void veach_set_scene_flags(RTCScene scene, unsigned int flags);

/* Flush-to-zero and denormals-are-zero for the calling thread, as Embree recommends. */
void veach_enable_flush_to_zero(void);

#endif
