/* sparse_walk_layered.h - the hooks that specialize sparse_walk_body.h for
 * sparse layered images (layered_private.h): a run header carries the
 * run's fragment total, a record is its count then its fragments, and
 * whole stretches of records are skipped with the per-run totals.
 *
 * Include it after defining ICETS_NAME and before sparse_walk_body.h, which
 * #undefs every hook; it has no include guard on purpose.
 */

#define ICETS_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETS_READ_RUN_EXTRA(p, c)                                           \
    ((c)->frags_left = (IceTSizeType)icetLoadU32(p),                         \
     (c)->frags_loaded += (c)->frags_left)
#define ICETS_WRITE_RUN_EXTRA(p, w) icetStoreU32((p), (IceTUInt)(w)->frags)
#define ICETS_SECTION_BYTES(c, active)                                       \
    ((active) == 0 ? (IceTInt64)0                                            \
     : (IceTInt64)(active)*ICET_LAYER_COUNT_BYTES                            \
       + (IceTInt64)(IceTUInt)(c)->frags_left*(c)->unit)
#define ICETS_CHECK_RUN(c, records, active)                                 \
    (!(c)->check_runs                                                        \
     || icetLayeredRunCountsValid((records), (IceTInt64)(active),            \
                                  (IceTInt64)(IceTUInt)(c)->frags_left,      \
                                  (c)->unit))
#define ICETS_SKIP_RECORDS(c, k, bytes, frags) \
    icetLayeredSkipRecords((c), (k), &(bytes), &(frags))
