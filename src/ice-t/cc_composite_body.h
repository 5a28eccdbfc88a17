/* cc_composite_body.h - template body: compositing two sparse images (front
 * and back, same pixel count) into a third, without decoding.
 *
 * Both inputs are walked run by run.  Where both are inactive the output is
 * inactive; where only one is active its records are copied a stretch per
 * memcpy; only where both are active is each pixel merged.  The output has
 * canonical runs (the writer of sparse_walk_body.h).
 *
 * Defines   static IceTByte *ICETCC_FUNCTION(IceTSparseCursor *front,
 *                   IceTSparseCursor *back, IceTSizeType num_pixels,
 *                   IceTByte *out);
 * returning the end of the output, or NULL when an input's runs are
 * corrupt (nothing is read out of bounds).
 *
 * Macros expected (all are #undef'd at the end of this file):
 *   ICETCC_FUNCTION       name of the function to define.
 *   ICETCC_SPLIT_NAME(x)  the ICETS_NAME of a sparse_walk_body.h instantiation
 *                         for the same record format (its cursor, writer
 *                         and record-taking functions are used).
 * and one of these two:
 *   ICETCC_MERGE(f, b, w) merges the record at front cursor f's pos with
 *                         the one at back cursor b's pos into writer w:
 *                         writes the result at w->out and advances f->pos,
 *                         b->pos and w->out past their records.  Classic:
 *                         the nearer depth, or "front over back".
 *                         Layered: the fragment lists merged by depth (the
 *                         hook also adds the fragments to w->frags and
 *                         takes them from f->frags_left, b->frags_left).
 *   ICETCC_MERGE_STRETCH(f, b, w, k)  merges the next k records of both
 *                         cursors (all active) as k ICETCC_MERGEs would;
 *                         lets a hook keep its cursors in registers over a
 *                         stretch (default: the loop of ICETCC_MERGE).
 * Optional:
 *   ICETCC_WRITER_NAME(x) the ICETS_NAME of the sparse_walk_body.h instantiation
 *                         whose writer makes the output, when its records
 *                         are not the inputs' (default ICETCC_SPLIT_NAME).
 *   ICETCC_COPY(c, w, k)  puts the next k records of cursor c (all active,
 *                         the other input inactive there) into w: moves
 *                         c->pos, c->frags_left and c->active_left past
 *                         them and counts them in w->active (default: the
 *                         records moved unchanged, one memmove).  With a
 *                         writer of another format, this converts them.
 */

#ifndef ICETCC_FUNCTION
#error "cc_composite_body.h needs ICETCC_FUNCTION"
#endif
#ifndef ICETCC_SPLIT_NAME
#error "cc_composite_body.h needs ICETCC_SPLIT_NAME"
#endif
#if !defined(ICETCC_MERGE) && !defined(ICETCC_MERGE_STRETCH)
#error "cc_composite_body.h needs ICETCC_MERGE or ICETCC_MERGE_STRETCH"
#endif
#ifndef ICETCC_MERGE_STRETCH
#define ICETCC_MERGE_STRETCH(f, b, w, k)                                     \
    do {                                                                     \
        IceTSizeType icetcc_i_;                                              \
        for (icetcc_i_ = 0; icetcc_i_ < (k); icetcc_i_++) {                  \
            ICETCC_MERGE(f, b, w);                                           \
        }                                                                    \
    } while (0)
#endif
#ifndef ICETCC_WRITER_NAME
#define ICETCC_WRITER_NAME(x) ICETCC_SPLIT_NAME(x)
#endif
#ifndef ICETCC_COPY
#define ICETCC_COPY(c, w, k)                                                 \
    do {                                                                     \
        IceTSizeType icetcc_bytes_, icetcc_frags_;                           \
        const IceTByte *icetcc_src_ = ICETCC_SPLIT_NAME(Take)(               \
            (c), (k), &icetcc_bytes_, &icetcc_frags_);                       \
        ICETCC_WRITER_NAME(WriterAddRecords)((w), icetcc_src_, (k),          \
                                             icetcc_bytes_, icetcc_frags_);  \
    } while (0)
#endif

static IceTByte *ICETCC_FUNCTION(IceTSparseCursor *front,
                                 IceTSparseCursor *back,
                                 IceTSizeType num_pixels,
                                 IceTByte *out)
{
    IceTSparseWriter writer;
    IceTSparseWriter *w = &writer;
    IceTSizeType left = num_pixels;

    ICETCC_WRITER_NAME(WriterBegin)(w, out);
    while (left > 0) {
        IceTSizeType k;
        while (front->inactive_left == 0 && front->active_left == 0) {
            if (!ICETCC_SPLIT_NAME(LoadRun)(front)) return NULL;
        }
        while (back->inactive_left == 0 && back->active_left == 0) {
            if (!ICETCC_SPLIT_NAME(LoadRun)(back)) return NULL;
        }
        if (front->inactive_left > 0 && back->inactive_left > 0) {
            k = front->inactive_left < back->inactive_left
              ? front->inactive_left : back->inactive_left;
            ICETCC_WRITER_NAME(WriterAddInactive)(w, k);
            front->inactive_left -= k;
            back->inactive_left -= k;
        } else if (front->inactive_left > 0) {
            k = front->inactive_left < back->active_left
              ? front->inactive_left : back->active_left;
            ICETCC_COPY(back, w, k);
            front->inactive_left -= k;
        } else if (back->inactive_left > 0) {
            k = front->active_left < back->inactive_left
              ? front->active_left : back->inactive_left;
            ICETCC_COPY(front, w, k);
            back->inactive_left -= k;
        } else {
            k = front->active_left < back->active_left
              ? front->active_left : back->active_left;
            ICETCC_MERGE_STRETCH(front, back, w, k);
            front->active_left -= k;
            back->active_left -= k;
            w->active += (IceTUInt)k;
        }
        left -= k;
    }
    return ICETCC_WRITER_NAME(WriterEnd)(w);
}

#undef ICETCC_FUNCTION
#undef ICETCC_SPLIT_NAME
#undef ICETCC_MERGE
#undef ICETCC_MERGE_STRETCH
#undef ICETCC_WRITER_NAME
#undef ICETCC_COPY
