// The bimanual skill graph (thesis §10.2, Fig. 10-5) on one process.
#include "domo/skills/bimanual_skills.hpp"

#include <stdexcept>

namespace domo::skills {

BimanualSkills BimanualSkills::declare(slate::Process& p, const BodyModules& body, const ArmPrimitives& right,
                                       const ArmPrimitives& left, slate::Wire<PersonState>& person,
                                       const BimanualSkillsParams& params) {
  if (right.side != body::Side::right || left.side != body::Side::left)
    throw std::invalid_argument("BimanualSkills: `right` and `left` must be the right and the left arm's primitives");
  BimanualSkills s;
  s.right_move = &p.add<PostureMove>(body, body::Side::right, params.move);
  s.left_move = &p.add<PostureMove>(body, body::Side::left, params.move);
  s.servo = &p.add<BimanualServoModule>(body, person, params.servo);
  s.fixture = &p.add<BimanualFixture>(
      BimanualFixtureModules{right, left, *s.right_move, *s.left_move, *s.servo, person}, params.fixture);
  return s;
}

}  // namespace domo::skills
