/* report.c - the main job's pictures, its table on stdout and
 * report.json. */
#include "mainjob.h"

#include "compare.h"
#include "exr_io.h"
#include "png_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PATH_SIZE 4200

/* Background of the PNGs (the EXRs keep alpha). */
static const float png_bg[3] = {0.08f, 0.08f, 0.10f};
/* Error at which the heat map turns white. */
#define HEAT_SCALE 0.1

static int write_pair(const mj_options *o, const char *stem, int frame, const float *rgba)
{
    char path[PATH_SIZE];
    int rc;
    mj_path(path, sizeof(path), o->out_dir, stem, frame, o->frames, "exr");
    rc = scene_exr_write_rgba(path, o->width, o->height, rgba, NULL);
    mj_path(path, sizeof(path), o->out_dir, stem, frame, o->frames, "png");
    return rc | scene_png_write(path, o->width, o->height, rgba, png_bg);
}

int mj_write_frame_images(const mj_options *o, int frame, const float *truth,
                          const float *layered, const float *early,
                          const float *classic)
{
    const size_t pixels = (size_t)o->width * (size_t)o->height;
    char path[PATH_SIZE];
    const float *row[5];
    float *heat = (float *)malloc(sizeof(float) * 4 * pixels);
    int rc, n = 0;
    if (!heat) return -1;
    rc = write_pair(o, "ground_truth", frame, truth) | write_pair(o, "classic", frame, classic);
    if (layered) rc |= write_pair(o, "layered", frame, layered);
    if (early) rc |= write_pair(o, "early", frame, early);
    scene_error_heatmap(classic, truth, pixels, HEAT_SCALE, heat);
    row[n++] = truth;
    if (layered) row[n++] = layered;
    if (early) row[n++] = early;
    row[n++] = classic;
    row[n++] = heat;
    mj_path(path, sizeof(path), o->out_dir, "side_by_side", frame, o->frames, "png");
    rc |= scene_png_write_row(path, o->width, o->height, n, row, png_bg, 8);
    free(heat);
    return rc;
}

/* Float: each fragment's colour and alpha are rounded once from the ray
 * caster's double sums (2^-24 on the result: colour plus alpha times what
 * lies behind), then one float blend step rounds three times (2^-25 each,
 * values <= 1); errors behind are only attenuated.  The ground truth
 * rounds once and may stop a ray 2^-24 early.  Per fragment 5*2^-25 plus
 * 3*2^-25 in all is below (n + 1)*2^-22.  Bytes: each fragment's colour
 * and alpha are rounded to 1/510 (1/255 on the result) and the blended
 * pixel once more. */
double mj_layered_bound(int fragments, int float_colour)
{
    double b = (fragments + 1) * ldexp(1.0, -22);
    if (!float_colour) b += (fragments + 0.5) / 255.0;
    return b;
}

/* Early blending does the same number of blends, only some sooner: a run
 * of k fragments that meet takes k - 1 early blends and one final blend
 * where late blending takes k final ones, each rounding alike in float, so
 * the float bound is the same.  In bytes each early blend rounds its
 * colour and its alpha to a byte once more (0.5/255 each), at most n - 1
 * of them, and an error in alpha carries into the colour of what is
 * blended over it: (n - 1)/255 more, as doc/layered.md derives. */
double mj_early_bound(int fragments, int float_colour)
{
    double b = mj_layered_bound(fragments, float_colour);
    if (!float_colour && fragments > 1) b += (fragments - 1) / 255.0;
    return b;
}

/* The composites of a run, as columns of the table and keys of the JSON. */
enum { MJ_COL_LATE, MJ_COL_EARLY, MJ_COL_CLASSIC, MJ_NUM_COLS };
static const char *const col_names[MJ_NUM_COLS] = {"late", "early", "classic"};

typedef struct summary {
    double render, generate, preblend, truth;
    mj_composite c[MJ_NUM_COLS];      /* times, bytes, fragments: means */
    double err[MJ_NUM_COLS][2], bound[MJ_NUM_COLS];
} summary;

static int col_ran(const mj_options *o, int col)
{
    if (col == MJ_COL_LATE) return (o->blend & MJ_BLEND_LATE) != 0;
    if (col == MJ_COL_EARLY) return (o->blend & MJ_BLEND_EARLY) != 0;
    return 1;
}

static const mj_composite *frame_col(const mj_frame *fr, int col)
{
    return col == MJ_COL_LATE ? &fr->layered : col == MJ_COL_EARLY ? &fr->early : &fr->classic;
}

static const double *frame_err(const mj_frame *fr, int col)
{
    return col == MJ_COL_LATE ? fr->err_layered
         : col == MJ_COL_EARLY ? fr->err_early : fr->err_classic;
}

/* Times, bytes and fragments: mean over frames; errors: worst frame;
 * bounds: the tightest frame's; an IceT error in any frame counts. */
static void summarise(const mj_run *run, summary *s)
{
    const int n = run->opt->frames;
    int f, i, col;
    memset(s, 0, sizeof(*s));
    for (f = 0; f < n; f++) {
        const mj_frame *fr = &run->frames[f];
        s->render += fr->render / n;
        s->generate += fr->generate / n;
        s->preblend += fr->preblend / n;
        s->truth += fr->truth / n;
        for (col = 0; col < MJ_NUM_COLS; col++) {
            const mj_composite *c = frame_col(fr, col);
            const double *e = frame_err(fr, col);
            for (i = 0; i < MJ_NUM_TIMES; i++) s->c[col].seconds[i] += c->seconds[i] / n;
            s->c[col].bytes_sent += c->bytes_sent / n;
            s->c[col].fragments_blended += c->fragments_blended / n;
            s->c[col].icet_error |= c->icet_error;
            for (i = 0; i < 2; i++)
                if (e[i] > s->err[col][i]) s->err[col][i] = e[i];
        }
        if (f == 0 || fr->bound < s->bound[MJ_COL_LATE]) s->bound[MJ_COL_LATE] = fr->bound;
        if (f == 0 || fr->bound_early < s->bound[MJ_COL_EARLY])
            s->bound[MJ_COL_EARLY] = fr->bound_early;
    }
}

static const char *const time_names[MJ_NUM_TIMES] = {
    "compress", "composite", "  merge", "  blend", "collect", "total draw"};
static const char *const json_names[MJ_NUM_TIMES] = {
    "compress", "composite", "merge", "blend", "collect", "total_draw"};

/* One row: a label, then per column that ran a number (format fmt, times
 * scale) or the text `dash` where the column has none (has[col] 0). */
static void row(const mj_options *o, const char *label, const char *fmt, double scale,
                const double v[MJ_NUM_COLS], const int has[MJ_NUM_COLS], const char *dash)
{
    int col;
    printf("%-28s", label);
    for (col = 0; col < MJ_NUM_COLS; col++) {
        if (!col_ran(o, col)) continue;
        if (has[col]) printf(fmt, scale * v[col]);
        else printf(" %12s", dash);
    }
    printf("\n");
}

void mj_print_report(const mj_run *run)
{
    static const int all[MJ_NUM_COLS] = {1, 1, 1}, layered[MJ_NUM_COLS] = {1, 1, 0};
    static const int classic_only[MJ_NUM_COLS] = {0, 0, 1};
    const mj_options *o = run->opt;
    double v[MJ_NUM_COLS];
    summary s;
    int r, i, col;
    summarise(run, &s);
    printf("mainjob: %d ranks, image %dx%d %s, volume %dx%dx%d (seed %llu), blocks %dx%dx%d %s"
           " (%d face contacts), strategy %s, single-image %s, %d frame%s\n",
           run->num_ranks, o->width, o->height, o->float_colour ? "RGBA_FLOAT" : "RGBA_UBYTE",
           o->vol[0], o->vol[1], o->vol[2], o->seed, o->blocks[0], o->blocks[1],
           o->blocks[2], scene_assign_name(o->assign), run->face_contacts,
           mj_strategy_name(o->strategy), mj_single_image_name(o->single_image),
           o->frames, o->frames == 1 ? "" : "s");
    printf("layers per rank:");
    for (r = 0; r < run->num_ranks; r++) printf(" %d", run->layers[r]);
    printf(" (sum %d); classic order, front first:", run->total_layers);
    for (r = 0; r < run->num_ranks; r++) printf(" %d", run->order[r]);
    printf("%s\n", run->unordered ? " (ignored: the strategy does not order)" : "");
    printf("%-28s", o->frames > 1 ? "ms, slowest rank, mean" : "ms, slowest rank");
    for (col = 0; col < MJ_NUM_COLS; col++)
        if (col_ran(o, col)) printf(" %12s", col_names[col]);
    printf("\n");
    /* The render is one for all columns: its time under the first. */
    printf("%-28s", o->load_dir ? "render (loaded)" : "render");
    for (col = 0, i = 0; col < MJ_NUM_COLS; col++) {
        if (!col_ran(o, col)) continue;
        if (i++ == 0) printf(" %12.1f", 1e3 * s.render);
        else printf(" %12s", "same");
    }
    printf("\n");
    v[MJ_COL_CLASSIC] = s.preblend;
    row(o, "pre-blend", " %12.1f", 1e3, v, classic_only, "-");
    for (i = 0; i < MJ_NUM_TIMES; i++) {
        for (col = 0; col < MJ_NUM_COLS; col++) v[col] = s.c[col].seconds[i];
        row(o, time_names[i], " %12.2f", 1e3, v, i == MJ_T_MERGE ? layered : all, "-");
    }
    for (col = 0; col < MJ_NUM_COLS; col++) v[col] = s.c[col].bytes_sent;
    row(o, "bytes sent, all ranks", " %12.0f", 1.0, v, all, "-");
    for (col = 0; col < MJ_NUM_COLS; col++) v[col] = s.c[col].fragments_blended;
    row(o, "fragments at last stage", " %12.0f", 1.0, v, layered, "-");
    for (col = 0; col < MJ_NUM_COLS; col++) v[col] = s.err[col][0];
    row(o, "RMSE vs ground truth", " %12.3g", 1.0, v, all, "-");
    for (col = 0; col < MJ_NUM_COLS; col++) v[col] = s.err[col][1];
    row(o, "max error vs ground truth", " %12.3g", 1.0, v, all, "-");
    row(o, "allowed max error", " %12.3g", 1.0, s.bound, layered, "-");
    if (o->load_dir)
        printf("other: ground truth loaded in %.1f ms\n", 1e3 * s.truth);
    else
        printf("other: generate blocks %.1f ms; ground truth: generate %.1f ms, render %.1f ms\n",
               1e3 * s.generate, 1e3 * run->truth_generate, 1e3 * s.truth);
}

/* "name": {times, bytes, [fragments,] icet_error} */
static void json_times(FILE *f, const char *name, const mj_composite *c, int layered,
                       const char *end)
{
    int i;
    fprintf(f, "\"%s\": {", name);
    for (i = 0; i < MJ_NUM_TIMES; i++) fprintf(f, "\"%s\": %.6g, ", json_names[i], c->seconds[i]);
    fprintf(f, "\"bytes_sent\": %.0f, ", c->bytes_sent);
    if (layered) fprintf(f, "\"fragments_blended\": %.0f, ", c->fragments_blended);
    fprintf(f, "\"icet_error\": %s}%s", c->icet_error ? "true" : "false", end);
}

/* The composites that ran and their "error" object. */
static void json_composites(FILE *f, const mj_options *o, const mj_composite *const c[],
                            const double *const err[], const double bound[],
                            const char *indent)
{
    int col, first = 1;
    for (col = 0; col < MJ_NUM_COLS; col++)
        if (col_ran(o, col)) {
            json_times(f, col_names[col], c[col], col != MJ_COL_CLASSIC, ",\n");
            fputs(indent, f);
        }
    fprintf(f, "\"error\": {");
    for (col = 0; col < MJ_NUM_COLS; col++) {
        if (!col_ran(o, col)) continue;
        fprintf(f, "%s\"%s\": {\"rmse\": %.6g, \"max\": %.6g", first ? "" : ", ",
                col_names[col], err[col][0], err[col][1]);
        first = 0;
        if (col != MJ_COL_CLASSIC) fprintf(f, ", \"bound\": %.6g", bound[col]);
        fprintf(f, "}");
    }
    fprintf(f, "}}");
}

static const char *blend_name(int blend)
{
    return blend == MJ_BLEND_LATE ? "late" : blend == MJ_BLEND_EARLY ? "early" : "both";
}

int mj_write_json(const mj_run *run)
{
    const mj_options *o = run->opt;
    char path[PATH_SIZE];
    FILE *f;
    summary s;
    const mj_composite *c[MJ_NUM_COLS];
    const double *err[MJ_NUM_COLS];
    double bound[MJ_NUM_COLS];
    int r, k, col;
    summarise(run, &s);
    mj_path(path, sizeof(path), o->out_dir, "report", -1, 1, "json");
    f = fopen(path, "w");
    if (!f) {
        perror(path);
        return -1;
    }
    fprintf(f, "{\n  \"ranks\": %d,\n  \"image\": [%d, %d],\n  \"colour_format\": \"%s\",\n",
            run->num_ranks, o->width, o->height, o->float_colour ? "float" : "ubyte");
    fprintf(f, "  \"volume\": [%d, %d, %d],\n  \"seed\": %llu,\n  \"blocks\": [%d, %d, %d],\n",
            o->vol[0], o->vol[1], o->vol[2], o->seed, o->blocks[0], o->blocks[1], o->blocks[2]);
    fprintf(f, "  \"assign\": \"%s\",\n  \"face_contacts\": %d,\n  \"strategy\": \"%s\",\n"
            "  \"single_image_strategy\": \"%s\",\n  \"classic_order_ignored\": %s,\n"
            "  \"loaded_render\": %s,\n  \"blend\": \"%s\",\n",
            scene_assign_name(o->assign), run->face_contacts, mj_strategy_name(o->strategy),
            mj_single_image_name(o->single_image), run->unordered ? "true" : "false",
            o->load_dir ? "true" : "false", blend_name(o->blend));
    fprintf(f, "  \"layers_per_rank\": [");
    for (r = 0; r < run->num_ranks; r++)
        fprintf(f, "%d%s", run->layers[r], r + 1 < run->num_ranks ? ", " : "");
    fprintf(f, "],\n  \"times_are\": \"seconds, slowest rank; bytes and fragments summed over"
            " ranks\",\n");
    fprintf(f, "  \"frames\": [\n");
    for (k = 0; k < o->frames; k++) {
        const mj_frame *fr = &run->frames[k];
        fprintf(f, "    {\"azimuth\": %.6g, \"render\": %.6g, \"generate\": %.6g, "
                "\"preblend\": %.6g, \"ground_truth\": %.6g,\n     ",
                fr->azimuth, fr->render, fr->generate, fr->preblend, fr->truth);
        for (col = 0; col < MJ_NUM_COLS; col++) {
            c[col] = frame_col(fr, col);
            err[col] = frame_err(fr, col);
        }
        bound[MJ_COL_LATE] = fr->bound;
        bound[MJ_COL_EARLY] = fr->bound_early;
        bound[MJ_COL_CLASSIC] = 0.0;
        json_composites(f, o, c, err, bound, "     ");
        fprintf(f, "%s\n", k + 1 < o->frames ? "," : "");
    }
    fprintf(f, "  ],\n  \"summary\": {\"frames\": %d, \"render\": %.6g, \"preblend\": %.6g, "
            "\"ground_truth\": %.6g, \"ground_truth_generate\": %.6g,\n    ",
            o->frames, s.render, s.preblend, s.truth, run->truth_generate);
    for (col = 0; col < MJ_NUM_COLS; col++) {
        c[col] = &s.c[col];
        err[col] = s.err[col];
    }
    json_composites(f, o, c, err, s.bound, "    ");
    fprintf(f, ",\n  \"failures\": %d\n}\n", run->failures);
    if (fclose(f) != 0) return -1;
    return 0;
}
