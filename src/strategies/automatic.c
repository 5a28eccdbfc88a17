/* automatic.c - the default single-image strategy.
 *
 * Radix-kr for real groups (it takes any size without large prime
 * rounds); a member alone keeps its image; an empty group gives a
 * cleared image.
 */

#include "common.h"

#include <IceT.h>
#include <IceTDevImage.h>

void
icetAutomaticCompose(const IceTInt *compose_group,
                     IceTInt group_size,
                     IceTInt image_dest,
                     IceTSparseImage input_image,
                     IceTSparseImage *result_image,
                     IceTSizeType *piece_offset)
{
    *piece_offset = 0;
    if (group_size > 1) {
        icetRadixkrCompose(compose_group, group_size, image_dest,
                           input_image, result_image, piece_offset);
    } else if (group_size == 1) {
        *result_image = input_image;
    } else {
        *result_image = icetStrategyClearedImage(
            icetSparseImageGetWidth(input_image),
            icetSparseImageGetHeight(input_image));
    }
}
