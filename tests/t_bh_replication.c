/* ranks: 1 2 3 5 8 */
/* t_bh_replication.c - data replication groups.
 *
 * icetDataReplicationGroup takes only groups holding this rank, of real
 * ranks (else ICET_INVALID_VALUE and no change); icetDataReplicationGroupColor
 * forms groups of equal colours (collective); icetCopyState leaves the
 * destination's group alone.  In a frame the members of a group share
 * the work on their common geometry: their readback areas add up to the
 * region, each smaller than it; with at least as many tiles as members
 * the tiles are dealt out whole (one callback per tile over the group);
 * the composited image is the geometry drawn once, for every strategy.
 */

#include "bh_scene.h"
#include "harness.h"

#include <IceT.h>
#include <IceTDevCommunication.h>

#include <stdio.h>
#include <stdlib.h>

static void check_api(void)
{
    const int ranks = th_size(), rank = th_rank();
    IceTContext context, other;
    IceTInt group[3], got[8], size = 0;

    th_config("replication group arguments");
    context = icetCreateContext(th_comm());
    icetDiagnostics(ICET_DIAG_OFF);
    icetGetIntegerv(ICET_DATA_REPLICATION_GROUP_SIZE, &size);
    TH_CHECK_INT(size, 1);
    icetGetIntegerv(ICET_DATA_REPLICATION_GROUP, got);
    TH_CHECK_INT(got[0], rank);

    if (ranks > 1) {
        group[0] = (rank + 1) % ranks;   /* not this rank */
        icetDataReplicationGroup(1, group);
        TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    }
    group[0] = rank;
    group[1] = ranks;                    /* no such rank */
    icetDataReplicationGroup(2, group);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetDataReplicationGroup(0, group);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetGetIntegerv(ICET_DATA_REPLICATION_GROUP_SIZE, &size);
    TH_CHECK_INT(size, 1);

    /* Pairs of ranks 2k, 2k+1. */
    icetDataReplicationGroupColor(rank/2);
    TH_CHECK_NO_ICET_ERROR();
    icetGetIntegerv(ICET_DATA_REPLICATION_GROUP_SIZE, &size);
    TH_CHECK_INT(size, (rank/2)*2 + 1 < ranks ? 2 : 1);
    icetGetIntegerv(ICET_DATA_REPLICATION_GROUP, got);
    TH_CHECK_INT(got[0], (rank/2)*2);
    if (size == 2) TH_CHECK_INT(got[1], (rank/2)*2 + 1);

    /* Copying state keeps the destination's own group. */
    other = icetCreateContext(th_comm());
    icetCopyState(other, context);
    icetGetIntegerv(ICET_DATA_REPLICATION_GROUP_SIZE, &size);
    TH_CHECK_INT(size, 1);
    icetGetIntegerv(ICET_DATA_REPLICATION_GROUP, got);
    TH_CHECK_INT(got[0], rank);
    icetDestroyContext(other);
    icetSetContext(context);
    icetDestroyContext(context);
    th_config_end();
}

/* All ranks in groups of group_size consecutive ranks, geometry of the
 * group's first rank. */
static void check_frames(int group_size, int ntiles)
{
    static const double bg[4] = { 0.2, 0.2, 0.2, 1.0 };
    const int ranks = th_size(), rank = th_rank();
    IceTContext context = icetCreateContext(th_comm());
    bh_scene scene;
    bh_expect e;
    long long *all;
    int r, s, t, leader = rank - rank % group_size;
    int members = leader + group_size <= ranks ? group_size : ranks - leader;
    char what[120];

    all = malloc(sizeof(long long)*2*(size_t)ranks);
    if (all == NULL || !bh_scene_init(&scene, ranks)) {
        TH_CHECK(0, "out of memory");
        free(all);
        icetDestroyContext(context);
        return;
    }
    icetResetTiles();
    for (t = 0; t < ntiles; t++) {
        icetAddTile(20*t, 0, 20, 16, t % ranks);
    }
    icetDisable(ICET_FLOATING_VIEWPORT);
    bh_use_mode(ICET_COMPOSITE_MODE_Z_BUFFER);
    bh_pixel_projection(&scene);
    for (r = 0; r < ranks; r++) {
        int first = r - r % group_size;
        bh_default_look(&scene, first, 0);
        /* Group geometry spans every tile, inset by its index. */
        bh_set_rect(&scene, first, 1 + first % 3, 1 + first % 4,
                    20*ntiles - 1 - first % 2, 15 - first % 3, 0.0);
        /* Bounds a quarter pixel inside, so rounding cannot widen the
         * region by a pixel. */
        scene.geom[first].box[0] += 0.25;
        scene.geom[first].box[1] -= 0.25;
        scene.geom[first].box[2] += 0.25;
        scene.geom[first].box[3] -= 0.25;
        scene.geom[r] = scene.geom[first];
        scene.geom[r].leader = first;
    }
    icetDataReplicationGroupColor(leader);
    e.mode = ICET_COMPOSITE_MODE_Z_BUFFER;
    e.color_format = ICET_IMAGE_COLOR_RGBA_UBYTE;
    e.bg = bg;
    e.correct = 0;
    e.order = NULL;
    e.ordered = 1;
    for (s = 0; s < 5; s++) {
        long long mine[2], area, pixels = 0, calls = 0;
        const bh_geometry *g = &scene.geom[rank];
        if (!bh_strategy_available(bh_strategies[s])) continue;
        icetStrategy(bh_strategies[s]);
        snprintf(what, sizeof(what), "%s", bh_strategy_name(bh_strategies[s]));
        bh_scene_reset_calls(&scene);
        bh_frame(&scene, &e, what);
        mine[0] = scene.readback_pixels;
        mine[1] = scene.calls;
        icetCommAllgather(mine, 2*(IceTSizeType)sizeof(long long), ICET_BYTE,
                          all);
        for (r = leader; r < leader + members; r++) {
            pixels += all[2*r];
            calls += all[2*r + 1];
        }
        area = (long long)(g->box[1] - g->box[0] + 0.5)
               *(long long)(g->box[3] - g->box[2] + 0.5);
        /* Every pixel of the region is read once, by one member. */
        TH_CHECK(pixels == area, "%s: the group read %lld pixels of a"
                 " %lld pixel region", what, pixels, area);
        if (members > 1) {
            TH_CHECK(mine[0] < area, "%s: a member read the whole region",
                     what);
        }
        if (members <= ntiles) {
            TH_CHECK(calls == ntiles, "%s: %lld callbacks for %d tiles",
                     what, calls, ntiles);
        }
    }
    bh_scene_free(&scene);
    free(all);
    icetDestroyContext(context);
}

int t_bh_replication(void)
{
    const int ranks = th_size();
    int group_size, ntiles;
    check_api();
    for (group_size = 1; group_size <= ranks && group_size <= 3;
         group_size++) {
        for (ntiles = 1; ntiles <= 3; ntiles++) {
            if (ntiles > ranks) continue;
            th_config("replication groups of %d, %d tiles", group_size,
                      ntiles);
            check_frames(group_size, ntiles);
            th_config_end();
        }
    }
    return th_failures() ? 1 : 0;
}
