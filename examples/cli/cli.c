/* The command-line tool's shared parts (cli.h). */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 200809L
#endif

#include "cli.h"

#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#if defined(_WIN32)
#include <direct.h>
#define ISEAM_MKDIR(p) _mkdir(p)
#define ISEAM_RMDIR(p) _rmdir(p)
#else
#include <unistd.h>
#define ISEAM_MKDIR(p) mkdir((p), 0777)
#define ISEAM_RMDIR(p) rmdir(p)
#endif

/* ------------------------------------------------------------ messages */

const char* g_command = "";

void usage_error(const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    fprintf(stderr, "iseam %s: ", g_command);
    vfprintf(stderr, fmt, args);
    fprintf(stderr, "\nTry 'iseam %s --help'.\n", g_command);
    va_end(args);
}

int library_error(void) {
    fprintf(stderr, "iseam: %s\n", iseam_last_error());
    return EXIT_FAILURE;
}

int error(const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    fprintf(stderr, "iseam: ");
    vfprintf(stderr, fmt, args);
    fprintf(stderr, "\n");
    va_end(args);
    return EXIT_FAILURE;
}

/* ------------------------------------------------------ value parsers */

/* Unsigned decimal integer, whole string, no sign. */
static int parse_u64(const char* s, unsigned long long max, unsigned long long* out) {
    char* end = NULL;
    unsigned long long v;
    if (!s || *s < '0' || *s > '9') return 0;
    errno = 0;
    v = strtoull(s, &end, 10);
    if (errno != 0 || *end != '\0' || v > max) return 0;
    *out = v;
    return 1;
}

/* "X,Y,W,H": four unsigned 32-bit integers. */
static int parse_rect(const char* s, iseam_rect* out) {
    unsigned long long v[4];
    char buf[96];
    char* p = buf;
    int k;
    if (strlen(s) >= sizeof buf) return 0;
    strcpy(buf, s);
    for (k = 0; k < 4; ++k) {
        char* comma = k < 3 ? strchr(p, ',') : NULL;
        if (k < 3 && !comma) return 0;
        if (comma) *comma = '\0';
        if (!parse_u64(p, UINT32_MAX, &v[k])) return 0;
        p = comma ? comma + 1 : p;
    }
    out->x = (uint32_t)v[0];
    out->y = (uint32_t)v[1];
    out->width = (uint32_t)v[2];
    out->height = (uint32_t)v[3];
    return 1;
}

/* A byte count (see CLI_BYTES); 0 after a usage message. */
static int parse_bytes(const char* name, const char* s, uint64_t* out) {
    static const char units[] = "KMGT";
    char* end = NULL;
    unsigned long long v;
    const char* unit = NULL;
    if (strcmp(s, "none") == 0) {
        *out = UINT64_MAX;
        return 1;
    }
    errno = 0;
    v = (*s >= '0' && *s <= '9') ? strtoull(s, &end, 10) : 0;
    if (!end || errno != 0 || v == 0 || (*end && (end[1] || !(unit = strchr(units, *end))))) {
        usage_error("%s expects a size such as 2G, 512M or 1048576 (bytes), or 'none'; got '%s'", name, s);
        return 0;
    }
    if (*end) {
        int shift = 10 * (int)(unit - units + 1);
        if (v > (UINT64_MAX >> shift)) {
            usage_error("%s: %s is too large", name, s);
            return 0;
        }
        v <<= shift;
    }
    *out = v;
    return 1;
}

/* The value v of option o, given as `spelled`, into its target. */
static int parse_value(const cli_option* o, const char* spelled, const char* v) {
    switch (o->kind) {
        case CLI_FLAG:
            *(int*)o->target = o->value;
            return 1;
        case CLI_STRING:
            *(const char**)o->target = v;
            return 1;
        case CLI_U32: {
            unsigned long long x;
            if (!parse_u64(v, UINT32_MAX, &x)) {
                usage_error("%s expects a non-negative integer, got '%s'", spelled, v);
                return 0;
            }
            if ((double)x < o->min || (double)x > o->max) {
                if (o->max >= (double)UINT32_MAX)
                    usage_error("%s must be >= %.0f%s%s", spelled, o->min, o->range_note ? "; " : "",
                                o->range_note ? o->range_note : "");
                else
                    usage_error("%s must be in [%.0f, %.0f]%s%s", spelled, o->min, o->max, o->range_note ? "; " : "",
                                o->range_note ? o->range_note : "");
                return 0;
            }
            *(uint32_t*)o->target = (uint32_t)x;
            return 1;
        }
        case CLI_U64: {
            unsigned long long x;
            if (!parse_u64(v, ULLONG_MAX, &x)) {
                usage_error("%s expects a non-negative integer, got '%s'", spelled, v);
                return 0;
            }
            *(uint64_t*)o->target = (uint64_t)x;
            return 1;
        }
        case CLI_DOUBLE: {
            char* end = NULL;
            double x = strtod(v, &end);
            int ok = end != v && *end == '\0' && x <= 1e300 && (o->value ? x >= o->min : x > o->min);
            if (!ok) {
                usage_error("%s expects a number %s %g, got '%s'", spelled, o->value ? ">=" : ">", o->min, v);
                return 0;
            }
            *(double*)o->target = x;
            return 1;
        }
        case CLI_BYTES:
            return parse_bytes(spelled, v, (uint64_t*)o->target);
        case CLI_SIZE: {
            char tail = 0;
            unsigned w = 0, h = 0;
            if (sscanf(v, "%ux%u%c", &w, &h, &tail) != 2 || w == 0 || h == 0 || w > o->max || h > o->max) {
                usage_error("%s expects WxH with W, H in [1, %.0f] (got '%s')", spelled, o->max, v);
                return 0;
            }
            ((uint32_t*)o->target)[0] = w;
            ((uint32_t*)o->target)[1] = h;
            return 1;
        }
        case CLI_FILTER:
            if (iseam_filter_parse(v, (iseam_filter*)o->target) != ISEAM_STATUS_OK) {
                usage_error("%s: %s", spelled, iseam_last_error());
                return 0;
            }
            return 1;
        case CLI_RECTS: {
            cli_rects* r = (cli_rects*)o->target;
            if (r->count == r->capacity) {
                usage_error("at most %zu %s options", r->capacity, o->name);
                return 0;
            }
            if (!parse_rect(v, &r->items[r->count])) {
                usage_error("%s expects X,Y,W,H (four non-negative integers), got '%s'", spelled, v);
                return 0;
            }
            ++r->count;
            return 1;
        }
        case CLI_CUSTOM:
            return o->parse(v, o->target);
    }
    return 0;
}

/* ------------------------------------------------------------- parsing */

int cli_wants_help(int argc, char** argv) {
    int i;
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--") == 0) return 0;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) return 1;
    }
    return 0;
}

/* Whether arg is `spelling` alone or "spelling=value" (*inline_value). */
static int spelled_as(const char* arg, const char* spelling, const char** inline_value) {
    size_t n;
    if (!spelling) return 0;
    n = strlen(spelling);
    if (strncmp(arg, spelling, n) != 0) return 0;
    if (arg[n] == '\0') return 1;
    if (arg[n] == '=') {
        *inline_value = arg + n + 1;
        return 1;
    }
    return 0;
}

int cli_parse(const cli_command* command, int argc, char** argv, const char** positional, size_t max_positional,
              size_t* positional_count, const char* too_many_note) {
    int i, options_done = 0;
    size_t k;
    *positional_count = 0;
    for (i = 1; i < argc; ++i) {
        const char* a = argv[i];
        if (!options_done && strcmp(a, "--") == 0) {
            options_done = 1;
            continue;
        }
        if (!options_done && a[0] == '-' && a[1] != '\0') {
            const cli_option* o = NULL;
            const char* spelled = NULL;
            const char* v = NULL;
            for (k = 0; k < command->option_count && !o; ++k) {
                const cli_option* c = &command->options[k];
                v = NULL;
                if (spelled_as(a, c->name, &v)) o = c, spelled = c->name;
                else if (spelled_as(a, c->alias, &v)) o = c, spelled = c->alias;
                if (o && !c->arg && v) o = NULL; /* "--flag=value": not a spelling of a flag */
            }
            if (!o) {
                usage_error("unknown option '%s'", a);
                return 0;
            }
            if (o->arg && !v) {
                if (i + 1 >= argc) {
                    usage_error("%s needs a value", spelled);
                    return 0;
                }
                v = argv[++i];
            }
            if (!parse_value(o, spelled, v)) return 0;
            if (o->seen) *o->seen = 1;
        } else if (*positional_count < max_positional) {
            positional[(*positional_count)++] = a;
        } else {
            usage_error("unexpected argument '%s'%s%s", a, too_many_note ? " " : "", too_many_note ? too_many_note : "");
            return 0;
        }
    }
    return 1;
}

/* ---------------------------------------------------------------- help */

/* The left column of an option's help: its label, or "alias, name arg". */
static void option_label(const cli_option* o, char* out, size_t size) {
    if (o->label)
        snprintf(out, size, "%s", o->label);
    else
        snprintf(out, size, "%s%s%s%s%s", o->alias ? o->alias : "", o->alias ? ", " : "", o->name, o->arg ? " " : "",
                 o->arg ? o->arg : "");
}

/* text's lines, the first after the label, the others indented to column. */
static void print_entry(FILE* out, const char* label, const char* text, int column) {
    const char* line = text;
    int width = column - 2;
    if ((int)strlen(label) + 1 > width) {
        fprintf(out, "  %s\n%*s", label, column, "");
    } else {
        fprintf(out, "  %-*s", width, label);
    }
    for (;;) {
        const char* end = strchr(line, '\n');
        if (!end) {
            fprintf(out, "%s\n", line);
            return;
        }
        fprintf(out, "%.*s\n%*s", (int)(end - line), line, column, "");
        line = end + 1;
    }
}

void cli_print_help(const cli_command* c, FILE* out) {
    size_t k, j;
    char label[96];
    int width = 19; /* label column: at least this, or the longest label + 2 (long ones get a line of their own) */
    for (k = 0; k < c->option_count; ++k) {
        int n;
        if (!c->options[k].help) continue;
        option_label(&c->options[k], label, sizeof label);
        n = (int)strlen(label) + 2;
        if (n > width && n <= 24) width = n;
    }
    fprintf(out, "%s\n\n%s", c->usage, c->description);
    /* sections in order of first appearance, each with its options */
    for (k = 0; k < c->option_count; ++k) {
        const char* section = c->options[k].section ? c->options[k].section : "options";
        int first = 1;
        for (j = 0; j < k; ++j)
            if (strcmp(c->options[j].section ? c->options[j].section : "options", section) == 0) first = 0;
        if (!first) continue;
        fprintf(out, "\n%s:\n", section);
        for (j = k; j < c->option_count; ++j) {
            const cli_option* o = &c->options[j];
            if (!o->help || strcmp(o->section ? o->section : "options", section) != 0) continue;
            option_label(o, label, sizeof label);
            print_entry(out, label, o->help, width + 2);
        }
        if (strcmp(section, "options") == 0) print_entry(out, "-h, --help", "this help", width + 2);
    }
}

/* ---------------------------------------------------------------- files */

char* join_path(const char* dir, const char* name) {
    size_t n = strlen(dir);
    int slash = n > 0 && dir[n - 1] != '/';
    char* p = (char*)malloc(n + (size_t)slash + strlen(name) + 1);
    if (!p) return NULL;
    memcpy(p, dir, n);
    if (slash) p[n++] = '/';
    strcpy(p + n, name);
    return p;
}

int is_directory(const char* path) {
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

int exists(const char* path) {
    struct stat st;
    return stat(path, &st) == 0;
}

int make_directories(const char* path, created_dirs* created) {
    size_t n = strlen(path), i;
    char* p = (char*)malloc(n + 1);
    if (!p) return error("out of memory"), 0;
    memcpy(p, path, n + 1);
    for (i = 1; i <= n; ++i) {
        if (p[i] != '/' && p[i] != '\0') continue;
        {
            char c = p[i];
            p[i] = '\0';
            if (!is_directory(p)) {
                if (exists(p)) {
                    error("%s: exists and is not a directory", p);
                    free(p);
                    return 0;
                }
                if (ISEAM_MKDIR(p) != 0 && !is_directory(p)) {
                    error("%s: cannot create directory: %s", p, strerror(errno));
                    free(p);
                    return 0;
                }
                if (created->count < MAX_CREATED_DIRS) {
                    created->paths[created->count] = (char*)malloc(i + 1);
                    if (created->paths[created->count]) memcpy(created->paths[created->count++], p, i + 1);
                }
            }
            p[i] = c;
        }
    }
    free(p);
    return 1;
}

void remove_created_dirs(created_dirs* created) {
    while (created->count > 0) {
        --created->count;
        ISEAM_RMDIR(created->paths[created->count]);
        free(created->paths[created->count]);
    }
}

void free_created_dirs(created_dirs* created) {
    int i;
    for (i = 0; i < created->count; ++i) free(created->paths[i]);
    created->count = 0;
}

int write_text_file(const char* path, const char* text) {
    size_t n = strlen(path);
    char* tmp = (char*)malloc(n + sizeof ".tmp-iseam");
    FILE* f;
    int ok;
    if (!tmp) return error("out of memory"), 0;
    memcpy(tmp, path, n);
    memcpy(tmp + n, ".tmp-iseam", sizeof ".tmp-iseam");
    f = fopen(tmp, "wb");
    if (!f) {
        error("%s: cannot open for writing: %s", path, strerror(errno));
        free(tmp);
        return 0;
    }
    ok = fputs(text, f) >= 0 && fputc('\n', f) != EOF;
    ok = (fclose(f) == 0) && ok;
    if (!ok) {
        error("%s: write failed: %s", path, strerror(errno));
        remove(tmp);
        free(tmp);
        return 0;
    }
    if (rename(tmp, path) != 0) {
        error("%s: cannot rename into place: %s", path, strerror(errno));
        remove(tmp);
        free(tmp);
        return 0;
    }
    free(tmp);
    return 1;
}

int atlas_map_info(const char* mesh_path, const char* map_path, int quiet, iseam_stitch_map_info* info) {
    iseam_stitch_map* map = NULL;
    char* guess = NULL;
    iseam_status s;
    if (!map_path) {
        const char* slash = strrchr(mesh_path, '/');
        size_t n = slash ? (size_t)(slash - mesh_path) + 1 : 0;
        guess = (char*)malloc(n + sizeof "atlas.ism");
        if (!guess) return error("out of memory"), 0;
        memcpy(guess, mesh_path, n);
        memcpy(guess + n, "atlas.ism", sizeof "atlas.ism");
        if (!exists(guess)) {
            free(guess);
            if (!quiet) error("%s: no atlas.ism beside the mesh: give --map MAP or --size WxH and --filter F", mesh_path);
            return 0;
        }
        map_path = guess;
    }
    s = iseam_stitch_map_load(map_path, &map);
    free(guess);
    if (s != ISEAM_STATUS_OK) return library_error(), 0;
    info->struct_size = sizeof *info;
    s = iseam_stitch_map_get_info(map, info);
    iseam_stitch_map_destroy(map);
    if (s != ISEAM_STATUS_OK) return library_error(), 0;
    return 1;
}
