/* The command-line tool's shared parts: messages, the option table every
 * subcommand declares (its flags, their values, limits and help: parsing and
 * --help both come from it), and the file helpers. C99 and the public C API
 * only. A subcommand is one file (build.c, stitch.c, ...) defining its
 * cli_command; main.c lists them. */
#ifndef ISEAM_CLI_H
#define ISEAM_CLI_H

#include "iseam/iseam.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h> /* EXIT_SUCCESS, EXIT_FAILURE */

#define EXIT_USAGE 2

/* ------------------------------------------------------------ messages */

/* Name of the running subcommand, for usage messages (main.c sets it). */
extern const char* g_command;

/* "iseam CMD: <message>" and a pointer to --help, on stderr. */
void usage_error(const char* fmt, ...);
/* "iseam: <the library's last error>"; returns EXIT_FAILURE. */
int library_error(void);
/* "iseam: <message>"; returns EXIT_FAILURE. */
int error(const char* fmt, ...);

/* --------------------------------------------------------------- options */

typedef enum cli_kind {
    CLI_FLAG,   /* no value: *(int*)target = value */
    CLI_STRING, /* *(const char**)target */
    CLI_U32,    /* *(uint32_t*)target, an integer in [min, max] */
    CLI_U64,    /* *(uint64_t*)target, any non-negative integer */
    CLI_DOUBLE, /* *(double*)target, a number > min (>= min when value is 1), at most 1e300 */
    CLI_BYTES,  /* *(uint64_t*)target: bytes, with K, M, G or T (powers of 1024), or 'none' (UINT64_MAX) */
    CLI_SIZE,   /* ((uint32_t*)target)[0], [1]: "WxH", each side in [1, max] */
    CLI_FILTER, /* *(iseam_filter*)target, by name */
    CLI_RECTS,  /* appended to *(cli_rects*)target: "X,Y,W,H" */
    CLI_CUSTOM  /* parse(value, target): returns 0 after its own usage message */
} cli_kind;

/* Rectangles given by a repeated option, at most capacity. */
typedef struct cli_rects {
    iseam_rect* items;
    size_t count, capacity;
} cli_rects;

typedef struct cli_option {
    const char* name;  /* "--scale" */
    const char* alias; /* "-o", or NULL */
    const char* arg;   /* the value's name in the help ("K"); NULL for a flag */
    cli_kind kind;
    void* target;
    double min, max;        /* limits (CLI_U32, CLI_DOUBLE; CLI_SIZE: max) */
    int value;              /* CLI_FLAG: what is stored; CLI_DOUBLE: 1 = min allowed */
    const char* range_note; /* appended to a range error ("omit it for the automatic scale") */
    int (*parse)(const char* value, void* target);
    int* seen; /* set to 1 when the option is given; may be NULL */
    /* Help: lines separated by '\n' (continuations indented to the column).
     * NULL: documented by another entry. label: the left column instead of
     * "alias, name arg". section: the heading it goes under (NULL: "options"). */
    const char* help;
    const char* label;
    const char* section;
} cli_option;

typedef struct cli_command {
    const char* name;
    int (*run)(int argc, char** argv); /* argv[0] is the command name */
    const char* summary;     /* one line for `iseam --help` */
    const char* usage;       /* "usage: ..." line(s), without the final newline */
    const char* description; /* the paragraphs under it */
    const cli_option* options;
    size_t option_count;
} cli_command;

/* The help of a command: usage, description, then its options by section
 * (and -h, --help), all from the table. */
void cli_print_help(const cli_command* command, FILE* out);

/* Whether argv asks for --help or -h (before any "--"). */
int cli_wants_help(int argc, char** argv);

/* Parses argv[1..argc) against the command's options ("--name value",
 * "--name=value", the alias likewise; "--" ends them). Operands go to
 * positional[0 .. max_positional); one more is "unexpected argument 'X'"
 * followed by too_many_note (may be NULL). Returns 1, or 0 after a usage
 * message. */
int cli_parse(const cli_command* command, int argc, char** argv, const char** positional, size_t max_positional,
              size_t* positional_count, const char* too_many_note);

/* ---------------------------------------------------------------- files */

char* join_path(const char* dir, const char* name); /* malloc'ed "dir/name", NULL when out of memory */
int is_directory(const char* path);
int exists(const char* path);

/* Directories made by make_directories(), removed again on failure. */
#define MAX_CREATED_DIRS 64
typedef struct created_dirs {
    char* paths[MAX_CREATED_DIRS];
    int count;
} created_dirs;

/* mkdir -p, remembering what it created. Returns 0 and prints on failure. */
int make_directories(const char* path, created_dirs* created);
void remove_created_dirs(created_dirs* created);
void free_created_dirs(created_dirs* created);

/* Writes text plus a newline to path through a temporary file and a rename,
 * as the library does for its own files. Returns 0 and prints on failure. */
int write_text_file(const char* path, const char* text);

/* The stitch map beside an atlas mesh: map_path if given, else atlas.ism in
 * the mesh's directory. Fills *info; returns 0 after a message on failure
 * (quiet = 0) or when there is none (quiet = 1, then nothing is printed). */
int atlas_map_info(const char* mesh_path, const char* map_path, int quiet, iseam_stitch_map_info* info);

/* ------------------------------------------------------------- commands */

/* One per file; an option table's targets are that file's statics (a command
 * runs once per process), so that `iseam help CMD` prints it without running. */
extern const cli_command kBuild, kStitch, kBake, kRender, kCheck, kExport, kTransfer, kInfo;

#endif
