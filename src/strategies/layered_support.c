/* layered_support.c - which strategies composite layered images.
 *
 * All of them: the single-image strategies move, cut and combine images
 * only through common.c, which handles both kinds; the multi-tile ones
 * through common.c and tile_exchange.c, which size layered buffers and
 * receives from the images themselves.  A strategy added later is refused
 * until it is checked with layered images (doc/layered.md).
 */

#include <IceT.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevStrategySelect.h>

IceTBoolean
icetStrategySupportsLayeredImages(IceTEnum strategy)
{
    switch (strategy) {
      case ICET_STRATEGY_SEQUENTIAL: case ICET_STRATEGY_DIRECT:
      case ICET_STRATEGY_SPLIT: case ICET_STRATEGY_REDUCE:
      case ICET_STRATEGY_VTREE:
        return ICET_TRUE;
      default:
        icetRaiseError(ICET_INVALID_ENUM, "Invalid strategy 0x%X.",
                       (unsigned)strategy);
        return ICET_FALSE;
    }
}

IceTBoolean
icetSingleImageStrategySupportsLayeredImages(IceTEnum strategy)
{
    switch (strategy) {
      /* All of them: every merge goes through the one composite call. */
      case ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC: case ICET_SINGLE_IMAGE_STRATEGY_BSWAP:
      case ICET_SINGLE_IMAGE_STRATEGY_TREE: case ICET_SINGLE_IMAGE_STRATEGY_RADIXK:
      case ICET_SINGLE_IMAGE_STRATEGY_RADIXKR: case ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING:
        return ICET_TRUE;
      default:
        icetRaiseError(ICET_INVALID_ENUM,
                       "Invalid single image strategy 0x%X.",
                       (unsigned)strategy);
        return ICET_FALSE;
    }
}
