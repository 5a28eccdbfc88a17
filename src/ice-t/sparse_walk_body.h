/* sparse_walk_body.h - template body: a cursor that reads the runs of a
 * sparse image and a writer of canonical runs, and with them the moving of
 * pixel ranges between sparse images without decoding: copy-pixels,
 * split, interlace, and the walks of the compositing and blending bodies.
 *
 * A cursor reads the runs of an input; a writer appends pixels to an output
 * and always emits canonical runs (maximal inactive then active stretches,
 * zero-length input runs absorbed), so a range copied here is byte for byte
 * what compressing that range directly gives.  Whole runs are skipped with
 * arithmetic and whole stretches of records move with one memmove (memmove:
 * a split may write its first part over its own input, never ahead of it).
 *
 * Defines, with ICETS_NAME(x) naming each:
 *   static void       ICETS_NAME(CursorInit)(IceTSparseCursor *c,
 *                         const IceTByte *runs, const IceTByte *runs_end,
 *                         IceTSizeType num_pixels, IceTSizeType unit);
 *   static IceTBoolean ICETS_NAME(Skip)(IceTSparseCursor *c, IceTSizeType n);
 *   static IceTBoolean ICETS_NAME(Copy)(IceTSparseCursor *c, IceTSizeType n,
 *                                       IceTSparseWriter *w);
 *   static IceTBoolean ICETS_NAME(LoadRun)(IceTSparseCursor *c);
 *   static const IceTByte *ICETS_NAME(Take)(IceTSparseCursor *c,
 *                         IceTSizeType k, IceTSizeType *bytes,
 *                         IceTSizeType *frags);
 *   static void       ICETS_NAME(WriterAddRecords)(IceTSparseWriter *w,
 *                         const IceTByte *src, IceTSizeType k,
 *                         IceTSizeType bytes, IceTSizeType frags);
 *   static void       ICETS_NAME(WriterBegin)(IceTSparseWriter *w,
 *                                             IceTByte *out);
 *   static void       ICETS_NAME(WriterAddInactive)(IceTSparseWriter *w,
 *                                                   IceTSizeType n);
 *   static IceTByte  *ICETS_NAME(WriterEnd)(IceTSparseWriter *w);
 * Skip and Copy return ICET_FALSE when the input's runs are corrupt
 * (overrun the pixel count or the used bytes); nothing is read out of
 * bounds.  `unit` is the classic record size (layered: fragment size).
 *
 * Macros expected (all are #undef'd at the end of this file):
 *   ICETS_NAME(x)         pastes a suffix onto x (e.g. x##Classic).
 * Layered hooks (leave them undefined for classic images):
 *   ICETS_RUN_HEADER_BYTES bytes of a run header (default 8; layered 12).
 *   ICETS_READ_RUN_EXTRA(p, c)  reads the header bytes after the two
 *                         counts at p into cursor c (layered: the fragment
 *                         total into c->frags_left); default none.
 *   ICETS_WRITE_RUN_EXTRA(p, w) writes w->frags (default none).
 *   ICETS_SECTION_BYTES(c, active)  bytes of the records of a run whose
 *                         header c just read, as IceTInt64 (default
 *                         active * c->unit).
 *   ICETS_CHECK_RUN(c, records, active)  nonzero when the records of the
 *                         run whose header c just read (fitting the
 *                         buffer) are consistent with it (default 1).
 *   ICETS_SKIP_RECORDS(c, k, bytes, frags)  sets IceTSizeType bytes and
 *                         frags to the size and fragment count of the next
 *                         k records at c->pos (default k * c->unit, 0).
 *                         Skipping part of a run is the only per-record
 *                         walk a layered image needs; whole runs use the
 *                         run's fragment total.
 */

/* IceTSparseCursor and IceTSparseWriter are in sparse_records.h, so that
 * hooks defined before this inclusion can use them. */

#ifndef ICETS_NAME
#error "sparse_walk_body.h needs ICETS_NAME"
#endif

#ifndef ICETS_RUN_HEADER_BYTES
#define ICETS_RUN_HEADER_BYTES 8
#endif
#ifndef ICETS_READ_RUN_EXTRA
#define ICETS_READ_RUN_EXTRA(p, c)
#endif
#ifndef ICETS_WRITE_RUN_EXTRA
#define ICETS_WRITE_RUN_EXTRA(p, w)
#endif
#ifndef ICETS_SECTION_BYTES
#define ICETS_SECTION_BYTES(c, active) ((IceTInt64)(active)*(c)->unit)
#endif
#ifndef ICETS_CHECK_RUN
#define ICETS_CHECK_RUN(c, records, active) 1
#endif
#ifndef ICETS_SKIP_RECORDS
#define ICETS_SKIP_RECORDS(c, k, bytes, frags) \
    do { (bytes) = (k)*(c)->unit; (frags) = 0; } while (0)
#endif
/* Not every includer uses every function. */
#if defined(__GNUC__)
#define ICETS_STATIC_ static __attribute__((unused))
#else
#define ICETS_STATIC_ static
#endif

ICETS_STATIC_ void ICETS_NAME(CursorInit)(IceTSparseCursor *c,
                                   const IceTByte *runs,
                                   const IceTByte *runs_end,
                                   IceTSizeType num_pixels,
                                   IceTSizeType unit)
{
    c->pos = runs;
    c->end = runs_end;
    c->inactive_left = 0;
    c->active_left = 0;
    c->frags_left = 0;
    c->pixels_left = num_pixels;
    c->unit = unit;
    c->blend_bg = NULL;
    c->frags_loaded = 0;
    c->check_runs = 0;
}

/* Loads the next run header; ICET_FALSE if it is not all there. */
ICETS_STATIC_ IceTBoolean ICETS_NAME(LoadRun)(IceTSparseCursor *c)
{
    IceTUInt inactive, active;
    if (c->end - c->pos < ICETS_RUN_HEADER_BYTES) return ICET_FALSE;
    inactive = icetLoadU32(c->pos);
    active = icetLoadU32(c->pos + 4);
    ICETS_READ_RUN_EXTRA(c->pos + 8, c);
    if (!icetRunFits(inactive, active, c->pixels_left,
                     ICETS_SECTION_BYTES(c, active),
                     (IceTInt64)(c->end - c->pos - ICETS_RUN_HEADER_BYTES))
        || !ICETS_CHECK_RUN(c, c->pos + ICETS_RUN_HEADER_BYTES, active)) {
        return ICET_FALSE;
    }
    c->pos += ICETS_RUN_HEADER_BYTES;
    c->inactive_left = (IceTSizeType)inactive;
    c->active_left = (IceTSizeType)active;
    c->pixels_left -= (IceTSizeType)(inactive + active);
    return ICET_TRUE;
}

/* After every pixel was read: ICET_TRUE when only empty runs are left
 * (what a walk of the whole input would accept). */
ICETS_STATIC_ IceTBoolean ICETS_NAME(AtEnd)(IceTSparseCursor *c)
{
    while (c->pos < c->end) {
        if (!ICETS_NAME(LoadRun)(c) || c->inactive_left != 0
            || c->active_left != 0) {
            return ICET_FALSE;
        }
    }
    return c->inactive_left == 0 && c->active_left == 0;
}

ICETS_STATIC_ IceTBoolean ICETS_NAME(Skip)(IceTSparseCursor *c, IceTSizeType n)
{
    while (n > 0) {
        IceTSizeType k, bytes, frags;
        if (c->inactive_left == 0 && c->active_left == 0) {
            if (!ICETS_NAME(LoadRun)(c)) return ICET_FALSE;
            continue;
        }
        if (c->inactive_left > 0) {
            k = n < c->inactive_left ? n : c->inactive_left;
            c->inactive_left -= k;
            n -= k;
            continue;
        }
        k = n < c->active_left ? n : c->active_left;
        ICETS_SKIP_RECORDS(c, k, bytes, frags);
        c->pos += bytes;
        c->active_left -= k;
        c->frags_left -= frags;
        n -= k;
    }
    return ICET_TRUE;
}

ICETS_STATIC_ void ICETS_NAME(WriterBegin)(IceTSparseWriter *w, IceTByte *out)
{
    w->run = out;
    w->out = out + ICETS_RUN_HEADER_BYTES;
    w->inactive = 0;
    w->active = 0;
    w->frags = 0;
}

ICETS_STATIC_ void ICETS_NAME(WriterCloseRun)(IceTSparseWriter *w)
{
    icetStoreU32(w->run, w->inactive);
    icetStoreU32(w->run + 4, w->active);
    ICETS_WRITE_RUN_EXTRA(w->run + 8, w);
}

ICETS_STATIC_ void ICETS_NAME(WriterAddInactive)(IceTSparseWriter *w,
                                          IceTSizeType n)
{
    if (n <= 0) return;
    if (w->active > 0) {
        ICETS_NAME(WriterCloseRun)(w);
        ICETS_NAME(WriterBegin)(w, w->out);
    }
    w->inactive += (IceTUInt)n;
}

/* Closes the last run (or drops the reserved header when no pixel came)
 * and returns the end of the output. */
ICETS_STATIC_ IceTByte *ICETS_NAME(WriterEnd)(IceTSparseWriter *w)
{
    if (w->inactive > 0 || w->active > 0) {
        ICETS_NAME(WriterCloseRun)(w);
        return w->out;
    }
    return w->run;
}

/* Takes the next k (<= c->active_left) records: returns where they start,
 * their bytes and fragments, and moves the cursor past them. */
ICETS_STATIC_ const IceTByte *ICETS_NAME(Take)(IceTSparseCursor *c, IceTSizeType k,
                                        IceTSizeType *bytes_out,
                                        IceTSizeType *frags_out)
{
    const IceTByte *start = c->pos;
    IceTSizeType bytes, frags;
    ICETS_SKIP_RECORDS(c, k, bytes, frags);
    c->pos += bytes;
    c->active_left -= k;
    c->frags_left -= frags;
    *bytes_out = bytes;
    *frags_out = frags;
    return start;
}

/* Appends k records at src (bytes, frags) to the open run of w. */
ICETS_STATIC_ void ICETS_NAME(WriterAddRecords)(IceTSparseWriter *w,
                                         const IceTByte *src,
                                         IceTSizeType k,
                                         IceTSizeType bytes,
                                         IceTSizeType frags)
{
    if (w->out != src) memmove(w->out, src, (size_t)bytes);
    w->out += bytes;
    w->active += (IceTUInt)k;
    w->frags += frags;
}

ICETS_STATIC_ IceTBoolean ICETS_NAME(Copy)(IceTSparseCursor *c, IceTSizeType n,
                                    IceTSparseWriter *w)
{
    while (n > 0) {
        IceTSizeType k, bytes, frags;
        const IceTByte *src;
        if (c->inactive_left == 0 && c->active_left == 0) {
            if (!ICETS_NAME(LoadRun)(c)) return ICET_FALSE;
            continue;
        }
        if (c->inactive_left > 0) {
            k = n < c->inactive_left ? n : c->inactive_left;
            ICETS_NAME(WriterAddInactive)(w, k);
            c->inactive_left -= k;
            n -= k;
            continue;
        }
        k = n < c->active_left ? n : c->active_left;
        src = ICETS_NAME(Take)(c, k, &bytes, &frags);
        ICETS_NAME(WriterAddRecords)(w, src, k, bytes, frags);
        n -= k;
    }
    return ICET_TRUE;
}

#undef ICETS_NAME
#undef ICETS_RUN_HEADER_BYTES
#undef ICETS_READ_RUN_EXTRA
#undef ICETS_WRITE_RUN_EXTRA
#undef ICETS_SECTION_BYTES
#undef ICETS_CHECK_RUN
#undef ICETS_SKIP_RECORDS
#undef ICETS_STATIC_
