/* decomposition.c - cutting the volume into blocks and dealing them. */
#include "decomposition.h"

#include <stdlib.h>
#include <string.h>

static uint64_t mix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static void block_ijk(const scene_decomp *d, int b, int ijk[3])
{
    ijk[0] = b % d->nblocks[0];
    ijk[1] = (b / d->nblocks[0]) % d->nblocks[1];
    ijk[2] = b / (d->nblocks[0] * d->nblocks[1]);
}

/* Face neighbours of b, up to 6; returns the count. */
static int face_neighbours(const scene_decomp *d, int b, int out[6])
{
    int ijk[3], a, n = 0, stride = 1;
    block_ijk(d, b, ijk);
    for (a = 0; a < 3; a++) {
        if (ijk[a] > 0) out[n++] = b - stride;
        if (ijk[a] + 1 < d->nblocks[a]) out[n++] = b + stride;
        stride *= d->nblocks[a];
    }
    return n;
}

/* Face neighbours of b owned by rank r, not counting block `skip`. */
static int touching(const scene_decomp *d, int b, int r, int skip)
{
    int nbr[6], nn = face_neighbours(d, b, nbr), q, n = 0;
    for (q = 0; q < nn; q++) n += nbr[q] != skip && d->owner[nbr[q]] == r;
    return n;
}

/* Swaps owners of block pairs while that removes face contacts; swaps keep
 * every rank's load. */
static void untangle(scene_decomp *d, const int *order, uint64_t *s)
{
    int nb = d->num_blocks, pass, i, k;
    for (pass = 0; pass < 64; pass++) {
        int improved = 0;
        for (i = 0; i < nb; i++) {
            int b1 = order[i], r1 = d->owner[b1];
            int start = (int)(mix64(s) % (uint64_t)nb);
            if (touching(d, b1, r1, -1) == 0) continue;
            /* A bounded random sample of partners keeps big grids cheap. */
            for (k = 0; k < nb && k < 256; k++) {
                int b2 = (start + k) % nb, r2 = d->owner[b2], before, after;
                if (r2 == r1) continue;
                before = touching(d, b1, r1, b2) + touching(d, b2, r2, b1);
                after = touching(d, b1, r2, b2) + touching(d, b2, r1, b1);
                if (after < before) {
                    d->owner[b1] = r2;
                    d->owner[b2] = r1;
                    improved = 1;
                    break;
                }
            }
        }
        if (!improved) break;
    }
}

static void assign_once(scene_decomp *d, uint64_t seed)
{
    int nb = d->num_blocks, p = d->num_ranks, i;
    int *order = (int *)malloc(sizeof(int) * (size_t)nb);
    int *load = (int *)calloc((size_t)p, sizeof(int));
    uint64_t s = seed ^ 0x5DEECE66Dull;
    if (!order || !load) {
        /* Degrade to the diagonal rule rather than fail. */
        for (i = 0; i < nb; i++) {
            int ijk[3];
            block_ijk(d, i, ijk);
            d->owner[i] = (ijk[0] + ijk[1] + ijk[2]) % p;
        }
        free(order); free(load);
        return;
    }
    for (i = 0; i < nb; i++) { order[i] = i; d->owner[i] = -1; }
    for (i = nb - 1; i > 0; i--) {
        int j = (int)(mix64(&s) % (uint64_t)(i + 1)), t = order[i];
        order[i] = order[j]; order[j] = t;
    }
    for (i = 0; i < nb; i++) {
        int b = order[i], nbr[6], nn = face_neighbours(d, b, nbr);
        int start = (int)(mix64(&s) % (uint64_t)p), least = nb, best = -1;
        int best_touch = 7, k, q;
        for (k = 0; k < p; k++)
            if (load[k] < least) least = load[k];
        /* Among the least loaded ranks, the one touching b least; ties go
         * to the first after a seeded start. */
        for (k = 0; k < p; k++) {
            int r = (start + k) % p, touch = 0;
            if (load[r] != least) continue;
            for (q = 0; q < nn; q++) touch += d->owner[nbr[q]] == r;
            if (touch < best_touch) { best = r; best_touch = touch; }
        }
        d->owner[b] = best;
        load[best]++;
    }
    untangle(d, order, &s);
    free(order);
    free(load);
}

/* A few seeded attempts, the one with the fewest contacts kept. */
static void assign_random(scene_decomp *d, uint64_t seed)
{
    int attempt, best = -1, *keep;
    keep = (int *)malloc(sizeof(int) * (size_t)d->num_blocks);
    for (attempt = 0; attempt < 16; attempt++) {
        int contacts;
        assign_once(d, seed + 0x9E3779B9ull * (uint64_t)attempt);
        contacts = scene_decomp_face_contacts(d, -1);
        if (best < 0 || contacts < best) {
            best = contacts;
            if (keep) memcpy(keep, d->owner, sizeof(int) * (size_t)d->num_blocks);
        }
        if (contacts == 0 || !keep || d->num_blocks > 4096) break;
    }
    if (keep) {
        memcpy(d->owner, keep, sizeof(int) * (size_t)d->num_blocks);
        free(keep);
    }
}

int scene_decomp_create(const int vol_dim[3], const int nblocks[3],
                        int num_ranks, scene_assign assign, uint64_t seed,
                        scene_decomp *d)
{
    int a, b;
    if (!d) return -1;
    memset(d, 0, sizeof(*d));
    if (!vol_dim || !nblocks || num_ranks < 1) return -1;
    for (a = 0; a < 3; a++)
        if (nblocks[a] < 1 || vol_dim[a] < 2 || nblocks[a] > vol_dim[a] - 1
            || nblocks[a] > 4096)
            return -1;
    for (a = 0; a < 3; a++) {
        d->vol_dim[a] = vol_dim[a];
        d->nblocks[a] = nblocks[a];
    }
    d->num_blocks = nblocks[0] * nblocks[1] * nblocks[2];
    d->num_ranks = num_ranks;
    for (a = 0; a < 3; a++) {
        int i, cells = vol_dim[a] - 1;
        d->cut[a] = (int *)malloc(sizeof(int) * (size_t)(nblocks[a] + 1));
        if (!d->cut[a]) { scene_decomp_free(d); return -1; }
        for (i = 0; i <= nblocks[a]; i++)
            d->cut[a][i] = (int)(((long long)i * cells) / nblocks[a]);
    }
    d->owner = (int *)malloc(sizeof(int) * (size_t)d->num_blocks);
    if (!d->owner) { scene_decomp_free(d); return -1; }
    for (b = 0; b < d->num_blocks; b++) {
        int ijk[3];
        block_ijk(d, b, ijk);
        switch (assign) {
        case SCENE_ASSIGN_ROUND_ROBIN: d->owner[b] = b % num_ranks; break;
        case SCENE_ASSIGN_SLABS:
            d->owner[b] = (int)(((long long)ijk[0] * num_ranks) / nblocks[0]);
            break;
        case SCENE_ASSIGN_RANDOM: /* below */
        case SCENE_ASSIGN_DIAGONAL:
        default: d->owner[b] = (ijk[0] + ijk[1] + ijk[2]) % num_ranks; break;
        }
    }
    if (assign == SCENE_ASSIGN_RANDOM) assign_random(d, seed);
    return 0;
}

void scene_decomp_free(scene_decomp *d)
{
    int a;
    if (!d) return;
    for (a = 0; a < 3; a++) free(d->cut[a]);
    free(d->owner);
    memset(d, 0, sizeof(*d));
}

int scene_assign_parse(const char *name, scene_assign *out)
{
    if (!name || !out) return -1;
    if (!strcmp(name, "diagonal")) *out = SCENE_ASSIGN_DIAGONAL;
    else if (!strcmp(name, "random")) *out = SCENE_ASSIGN_RANDOM;
    else if (!strcmp(name, "roundrobin") || !strcmp(name, "round_robin"))
        *out = SCENE_ASSIGN_ROUND_ROBIN;
    else if (!strcmp(name, "slabs")) *out = SCENE_ASSIGN_SLABS;
    else return -1;
    return 0;
}

const char *scene_assign_name(scene_assign a)
{
    switch (a) {
    case SCENE_ASSIGN_DIAGONAL: return "diagonal";
    case SCENE_ASSIGN_RANDOM: return "random";
    case SCENE_ASSIGN_ROUND_ROBIN: return "roundrobin";
    case SCENE_ASSIGN_SLABS: return "slabs";
    }
    return "unknown";
}

void scene_decomp_block_box(const scene_decomp *d, int b, int lo[3], int hi[3])
{
    int ijk[3], a;
    block_ijk(d, b, ijk);
    for (a = 0; a < 3; a++) {
        lo[a] = d->cut[a][ijk[a]];
        hi[a] = d->cut[a][ijk[a] + 1];
    }
}

int scene_decomp_rank_blocks(const scene_decomp *d, int rank, int *blocks)
{
    int b, n = 0;
    for (b = 0; b < d->num_blocks; b++)
        if (d->owner[b] == rank) {
            if (blocks) blocks[n] = b;
            n++;
        }
    return n;
}

void scene_decomp_rank_centroid(const scene_decomp *d, int rank, double c[3])
{
    double sum[3] = {0.0, 0.0, 0.0}, weight = 0.0;
    int b, a;
    for (b = 0; b < d->num_blocks; b++) {
        int lo[3], hi[3];
        double v;
        if (d->owner[b] != rank) continue;
        scene_decomp_block_box(d, b, lo, hi);
        v = (double)(hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
        for (a = 0; a < 3; a++) sum[a] += v * 0.5 * (lo[a] + hi[a]);
        weight += v;
    }
    for (a = 0; a < 3; a++)
        c[a] = weight > 0.0 ? sum[a] / weight : 0.5 * (d->vol_dim[a] - 1);
}

int scene_decomp_rank_bounds(const scene_decomp *d, int rank, double lo[3], double hi[3])
{
    int b, a, any = 0;
    for (b = 0; b < d->num_blocks; b++) {
        int blo[3], bhi[3];
        if (d->owner[b] != rank) continue;
        scene_decomp_block_box(d, b, blo, bhi);
        for (a = 0; a < 3; a++) {
            if (!any || blo[a] < lo[a]) lo[a] = blo[a];
            if (!any || bhi[a] > hi[a]) hi[a] = bhi[a];
        }
        any = 1;
    }
    return any;
}

int scene_decomp_face_contacts(const scene_decomp *d, int rank)
{
    int b, n = 0;
    for (b = 0; b < d->num_blocks; b++) {
        int nbr[6], nn = face_neighbours(d, b, nbr), q;
        if (rank >= 0 && d->owner[b] != rank) continue;
        for (q = 0; q < nn; q++)
            if (nbr[q] > b && d->owner[nbr[q]] == d->owner[b]) n++;
    }
    return n;
}
