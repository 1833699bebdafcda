// SPDX-License-Identifier: GPL-2.0-or-later
#include "soil_style_registry.h"

#include <map>
#include <string>

// fix_insert_stream.h must precede pair_gran_base.h (include-order quirk of
// the installed headers).
#include "fix_insert_stream.h"
#include "lammps.h"
#include "modify.h"
#include "contact_models.h"

// Ids of our cohesion models: the installed contact_model_constants.h only
// knows the stock ones.
namespace LIGGGHTS {
namespace ContactModels {
#define COHESION_MODEL(identifier, name, id) static const int identifier = id;
#include "soil_style_cohesion_model.h"
#undef COHESION_MODEL
}
}

#include "soil_style_cohesion_model.h"
#include "soil_style_fix.h"
#include "pair_gran_base.h"
#include "fix_wall_gran_base.h"

using namespace LAMMPS_NS;

namespace {

typedef Fix *(*FixCreator)(LAMMPS *, int, char **);
typedef std::map<std::string, FixCreator> FixCreatorMap;

// Modify::fix_map is private; an explicit instantiation may name a private
// member, which gives us a pointer-to-member without touching the class.
struct ModifyFixMap {
  typedef FixCreatorMap *Modify::*type;
  friend type fixMapMember(ModifyFixMap);
};
template <typename Tag, typename Tag::type Member>
struct PrivateMemberAccess {
  friend typename Tag::type fixMapMember(Tag) { return Member; }
};
template struct PrivateMemberAccess<ModifyFixMap, &Modify::fix_map>;

template <typename FixClass>
Fix *createFix(LAMMPS *lmp, int narg, char **arg)
{
  return new FixClass(lmp, narg, arg);
}

template <typename T>
LIGGGHTS::PairStyles::IGranularPairStyle *createPairStyle(LAMMPS *lmp, PairGran *parent,
                                                          const int64_t hash)
{
  return new T(lmp, parent, hash);
}

template <typename T>
LIGGGHTS::Walls::IGranularWall *createWallStyle(LAMMPS *lmp, FixWallGran *parent,
                                                const int64_t hash)
{
  return new T(lmp, parent, hash);
}

// One template instance per whitelisted combination, so a scene pays only
// for the models it names.
template <int NORMAL, int TANGENTIAL, int COHESION, int ROLLING, int SURFACE>
void registerGranularCombination()
{
  using namespace LIGGGHTS;
  typedef ContactModels::GranStyle<NORMAL, TANGENTIAL, COHESION, ROLLING, SURFACE> Style;
  typedef ContactModels::ContactModel<Style> Model;
  PairStyles::Factory::instance().addStyle("gran", Style::HASHCODE,
                                           &createPairStyle<PairStyles::Granular<Model> >);
  Walls::Factory::instance().addStyle("gran", Style::HASHCODE,
                                      &createWallStyle<Walls::Granular<Model> >);
}

void registerContactModelsOnce()
{
  static bool registered = false;
  if (registered) return;
  registered = true;

  using namespace LIGGGHTS::ContactModels;
  LIGGGHTS::ContactModels::Factory &models = LIGGGHTS::ContactModels::Factory::instance();
#define COHESION_MODEL(identifier, name, id) models.addCohesionModel(#name, id);
#include "soil_style_cohesion_model.h"
#undef COHESION_MODEL

#define GRAN_MODEL(NORMAL, TANGENTIAL, COHESION, ROLLING, SURFACE) \
  registerGranularCombination<NORMAL, TANGENTIAL, COHESION, ROLLING, SURFACE>();
#include "soil_style_contact_model.h"
#undef GRAN_MODEL
}

}  // namespace

namespace soil {

void registerStyles(LAMMPS *lmp)
{
  registerContactModelsOnce();

  FixCreatorMap &fixes = *(lmp->modify->*fixMapMember(ModifyFixMap()));
#define FIX_CLASS
#define FixStyle(key, Class) fixes[#key] = &createFix<Class>;
#include "soil_style_fix.h"
#undef FixStyle
#undef FIX_CLASS
}

}  // namespace soil
