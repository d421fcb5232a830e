/* Compiled as C: proves oic/oic.h is a C header, and exercises the API from C. */
#include <stdlib.h>

#include "oic/oic.h"

/* Decodes data and returns the sum of all voxel coordinates, or -1 - status on failure. */
long long oic_c_sum_of_coordinates(const uint8_t* data, size_t size) {
  oic_object* object = NULL;
  char error[128];
  oic_status status = oic_decode(data, size, NULL, &object, error, sizeof error);
  if (status != OIC_OK) return -1 - (long long)status;
  uint64_t n = oic_voxel_count(object);
  uint32_t* xyz = (uint32_t*)malloc((size_t)(n * 3 + 1) * sizeof *xyz);
  long long sum = 0;
  if (xyz && oic_voxels(object, xyz, (size_t)n * 3) == OIC_OK) {
    for (uint64_t i = 0; i < n * 3; ++i) sum += xyz[i];
  }
  free(xyz);
  oic_object_destroy(object);
  return sum;
}
