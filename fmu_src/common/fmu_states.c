#include "fmu_states.h"

#include <stdlib.h>
#include <string.h>

#include "model_variables.h"

static FmuState **find(FmuState *const *list, const void *state) {
    for (FmuState *const *link = list; *link; link = &(*link)->next)
        if (*link == state) return (FmuState **)link;
    return NULL;
}

int fmu_state_live(FmuState *const *list, const void *state) { return state && find(list, state) != NULL; }

int fmu_state_free(FmuState **list, void *state) {
    FmuState **link = find(list, state);
    if (!link) return 0;
    FmuState *s = *link;
    *link = s->next;
    s->magic = 0;
    free(s);
    return 1;
}

void fmu_states_free_all(FmuState **list) {
    for (FmuState *s = *list, *next; s; s = next) {
        next = s->next;
        s->magic = 0;
        free(s);
    }
    *list = NULL;
}

#if MODEL_CAN_GET_AND_SET_STATE /* what follows needs the model's state functions */

typedef struct {
    uint64_t magic;
    char guid[40]; /* the GUID (FMI 2.0) or instantiation token (FMI 3.0) */
    uint64_t state_size;
    uint64_t mode;
} SerialHeader;

static FmuState *new_state(FmuState **list, uint64_t magic) {
    FmuState *s = (FmuState *)calloc(1, sizeof *s + model_state_size());
    if (!s) return NULL;
    s->magic = magic;
    s->next = *list;
    *list = s;
    return s;
}

FmuState *fmu_state_save(FmuState **list, FmuState *into, uint64_t magic, uint64_t mode, const Model *model) {
    FmuState *s = into ? into : new_state(list, magic);
    if (!s) return NULL;
    s->mode = mode;
    model_save_state(model, s->model);
    return s;
}

size_t fmu_state_serialized_size(void) { return sizeof(SerialHeader) + model_state_size(); }

void fmu_state_serialize(const FmuState *s, uint64_t magic, unsigned char *bytes) {
    SerialHeader header;
    memset(&header, 0, sizeof header);
    header.magic = magic;
    strncpy(header.guid, MODEL_GUID, sizeof header.guid - 1);
    header.state_size = model_state_size();
    header.mode = s->mode;
    memcpy(bytes, &header, sizeof header);
    memcpy(bytes + sizeof header, s->model, model_state_size());
}

const char *fmu_state_check_serialized(const unsigned char *bytes, uint64_t magic, unsigned allowed_modes,
                                       int *corrupt) {
    SerialHeader header;
    memcpy(&header, bytes, sizeof header);
    *corrupt = 0;
    if (header.magic != magic || header.state_size != model_state_size() ||
        strncmp(header.guid, MODEL_GUID, sizeof header.guid) != 0)
        return "the bytes are not a state serialized by this FMU";
    *corrupt = 1;
    if (!(header.mode & allowed_modes) || (header.mode & ~(uint64_t)allowed_modes) || (header.mode & (header.mode - 1)))
        return "its instance state is not one of this interface type";
    const char *why = model_invalid_state(bytes + sizeof header);
    if (!why) *corrupt = 0;
    return why;
}

FmuState *fmu_state_deserialize(FmuState **list, uint64_t magic, const unsigned char *bytes) {
    FmuState *s = new_state(list, magic);
    if (!s) return NULL;
    SerialHeader header;
    memcpy(&header, bytes, sizeof header);
    s->mode = header.mode;
    memcpy(s->model, bytes + sizeof header, model_state_size());
    return s;
}

#endif
