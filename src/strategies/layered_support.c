/* layered_support.c - which strategies composite layered images.
 *
 * Every single-image strategy does: they move, cut and combine images only
 * through common.c, which handles both kinds.  Of the multi-tile
 * strategies, those whose compose function is built on the single-image
 * ones and the common helpers are listed here; a strategy added later is
 * refused until it is checked with layered images (doc/layered.md).
 */

#include <IceT.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevStrategySelect.h>

IceTBoolean
icetStrategySupportsLayeredImages(IceTEnum strategy)
{
    switch (strategy) {
      case ICET_STRATEGY_SEQUENTIAL:
        return ICET_TRUE;
      case ICET_STRATEGY_DIRECT:
      case ICET_STRATEGY_SPLIT:
      case ICET_STRATEGY_REDUCE:
      case ICET_STRATEGY_VTREE:
        return ICET_FALSE;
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
