// vtkLumenEndoscopeStyle: free flight through the lumen like a flexible endoscope (report,
// section "interactive navigation"). Every event moves or turns the camera by a fixed step, so
// the same events always give the same camera (and tests can inject them):
//
//   W / S          forward / back by StepLength along the view direction
//   A / D          left / right by StepLength
//   Left / Right   yaw by StepAngle about the view-up (turn left / right)
//   Up / Down      pitch by StepAngle about the camera's right axis (look up / down)
//   Q / E          roll by StepAngle about the view direction (counter-clockwise / clockwise
//                  as the viewer sees the camera turn)
//   left drag      look around: yaw and pitch by LookAnglePerPixel per pixel moved
//   wheel          forward / backward multiplies / divides StepLength by SpeedFactor
//
// The keys act on KeyPressEvent (their key symbols, either case); the letters are swallowed on
// CharEvent so VTK's default keys (e: exit, q: quit, s: surface, w: wireframe) do not fire.
// Every translation goes through lumen::rendering::WallCollision when a surface is set: the
// camera keeps its clearance and slides along the wall. When the wall stopped or deflected a
// move the style invokes CollisionEvent with the lumen::rendering::MoveResult as call data,
// the hook for a visual cue or force feedback. The focal point moves with the camera (the
// distance between them is kept).
//
// The style sets a wide field of view on the camera and drives a headlight: a positional spot
// light at the camera, pointing along the view direction, with a cone of half the field of view
// plus ConeMargin degrees (at most 89) and distance attenuation (constant, linear, quadratic)
// = (1, 0.02 / mm, 0.0004 / mm^2): 81 % at 10 mm, 33 % at 50 mm, 14 % at 100 mm, so the near
// wall is bright and the far lumen fades, as in an endoscope.
//
// While the camera moves the renderer draws fast frames (lumen::rendering::SetMoving: reduced
// resolution, and a scene's wall beyond the bends culled); StillDelay milliseconds after the last
// move a one-shot timer of the interactor draws the full-detail picture (RenderStill). Without
// timers (an interactor that cannot create them) every frame is drawn in full detail.
#ifndef vtkLumenEndoscopeStyle_h
#define vtkLumenEndoscopeStyle_h

#include "lumenCollision.h"

#include <vtkCommand.h>
#include <vtkInteractorStyle.h>
#include <vtkLight.h>
#include <vtkNew.h>

#include <memory>

class vtkCamera;
class vtkRenderWindowInteractor;

class vtkLumenEndoscopeStyle : public vtkInteractorStyle
{
public:
  static vtkLumenEndoscopeStyle* New();
  vtkTypeMacro(vtkLumenEndoscopeStyle, vtkInteractorStyle);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Invoked after a move the wall stopped or deflected; call data: a const
  /// lumen::rendering::MoveResult*.
  static constexpr unsigned long CollisionEvent = vtkCommand::UserEvent + 1;

  ///@{
  /// Distance moved per key press, mm. Default 1, range [0.001, 100].
  vtkSetClampMacro(StepLength, double, 0.001, 100.0);
  vtkGetMacro(StepLength, double);
  ///@}

  ///@{
  /// Angle turned per key press, degrees. Default 2, range [0.01, 90].
  vtkSetClampMacro(StepAngle, double, 0.01, 90.0);
  vtkGetMacro(StepAngle, double);
  ///@}

  ///@{
  /// Angle turned per pixel of a left-button drag, degrees. Default 0.2, range [0.001, 10].
  vtkSetClampMacro(LookAnglePerPixel, double, 0.001, 10.0);
  vtkGetMacro(LookAnglePerPixel, double);
  ///@}

  ///@{
  /// Factor on StepLength per wheel notch. Default 1.25, range [1, 10].
  vtkSetClampMacro(SpeedFactor, double, 1.0, 10.0);
  vtkGetMacro(SpeedFactor, double);
  ///@}

  ///@{
  /// Vertical field of view, degrees. Default 110 (an endoscope's wide angle), range [30, 170].
  /// Applied to the camera at every event and by ApplyView().
  vtkSetClampMacro(FieldOfView, double, 30.0, 170.0);
  vtkGetMacro(FieldOfView, double);
  ///@}

  ///@{
  /// Headlight cone angle beyond half the field of view, degrees. Default 10, range [0, 45].
  vtkSetClampMacro(ConeMargin, double, 0.0, 45.0);
  vtkGetMacro(ConeMargin, double);
  ///@}

  ///@{
  /// Fast frames while moving and the full-detail picture when the camera stops. Default on.
  vtkSetMacro(FastWhileMoving, bool);
  vtkGetMacro(FastWhileMoving, bool);
  vtkBooleanMacro(FastWhileMoving, bool);
  ///@}

  ///@{
  /// Fit the camera's clipping range to the renderer's visible props at every move and in
  /// ApplyView (vtkRenderer::ResetCameraClippingRange, which asks every actor's mapper for its
  /// bounds: on a wall drawn as dozens of chunks that is a few per cent of a frame). Off: the
  /// range is left as the camera has it, e.g. the endoscope's near and far planes that
  /// lumen::rendering::Scene::PlaceEndoscope sets. Default on.
  vtkSetMacro(AutoClippingRange, bool);
  vtkGetMacro(AutoClippingRange, bool);
  vtkBooleanMacro(AutoClippingRange, bool);
  ///@}

  ///@{
  /// Milliseconds without a move after which the still picture is drawn. Default 200, range
  /// [1, 10000].
  vtkSetClampMacro(StillDelay, int, 1, 10000);
  vtkGetMacro(StillDelay, int);
  ///@}

  ///@{
  /// Divisor of the width and height of the moving frames. Default 2, range [1, 8].
  vtkSetClampMacro(MovingResolutionFactor, int, 1, 8);
  vtkGetMacro(MovingResolutionFactor, int);
  ///@}

  /// Draws the full-detail picture now (what the still timer does) and cancels the timer.
  void RenderStill();

  /// The lumen surface to collide with (and optionally the path for the local radius); builds
  /// the wall locator once. nullptr: no collision. Throws lumen::Error as WallCollision does.
  void SetSurface(vtkPolyData* surface, vtkPolyData* path = nullptr,
    const lumen::rendering::CollisionParameters& parameters = {});
  /// A wall collision built elsewhere (off the UI thread, shared with other users); nullptr: none.
  void SetCollision(std::shared_ptr<const lumen::rendering::WallCollision> collision)
  {
    this->Collision = std::move(collision);
  }
  const lumen::rendering::WallCollision* GetCollision() const { return this->Collision.get(); }

  /// The headlight (added to the renderer the style drives at the first event or ApplyView).
  vtkLight* GetHeadlight() { return this->Headlight; }

  /// Applies the field of view and the headlight to `renderer`'s active camera now (without
  /// waiting for an event) and makes it the renderer the style drives. It does not draw: a
  /// program that places the camera draws the frame it wants (a jump draws full detail), while
  /// the style's own moves draw fast frames and the still picture after them.
  void ApplyView(vtkRenderer* renderer);

  ///@{
  /// The moves and turns the keys make, for programs that drive the camera directly.
  void MoveForward(double distance);
  void MoveRight(double distance);
  void Yaw(double degrees);
  void Pitch(double degrees);
  void Roll(double degrees);
  ///@}

  void OnKeyPress() override;
  void OnChar() override;
  void OnLeftButtonDown() override;
  void OnLeftButtonUp() override;
  void OnMouseMove() override;
  void OnMouseWheelForward() override;
  void OnMouseWheelBackward() override;

protected:
  vtkLumenEndoscopeStyle();
  ~vtkLumenEndoscopeStyle() override;

  /// The camera of the renderer under the event position (nullptr when there is none).
  vtkCamera* EventCamera();
  /// Moves the camera by `delta` (through the collision) and keeps the focal distance.
  void Translate(const Eigen::Vector3d& delta);
  /// Rotates the view direction and view-up by `angle` degrees about `axis` (unit).
  void Rotate(const Eigen::Vector3d& axis, double degrees);
  /// After one of the style's own moves: applies the camera, draws a fast frame and (re)arms
  /// the still timer.
  void Finish();
  /// The field of view, the headlight and (AutoClippingRange) the clipping range on the current
  /// renderer's camera.
  void ApplyCamera();
  /// (Re)starts the one-shot still timer; false when the interactor cannot make one.
  bool ArmStillTimer();
  static void OnStillTimer(vtkObject* caller, unsigned long event, void* client, void* data);

  double StepLength = 1.0;
  double StepAngle = 2.0;
  double LookAnglePerPixel = 0.2;
  double SpeedFactor = 1.25;
  double FieldOfView = 110.0;
  double ConeMargin = 10.0;
  bool FastWhileMoving = true;
  bool AutoClippingRange = true;
  int StillDelay = 200;
  int MovingResolutionFactor = 2;
  int StillTimer = 0; ///< the interactor's id of the armed timer, 0: none
  vtkRenderWindowInteractor* TimerInteractor = nullptr; ///< where the timer observer sits
  unsigned long TimerObserver = 0;

  std::shared_ptr<const lumen::rendering::WallCollision> Collision;
  vtkNew<vtkLight> Headlight;
  bool Looking = false;
  int LastPosition[2] = { 0, 0 };

private:
  vtkLumenEndoscopeStyle(const vtkLumenEndoscopeStyle&) = delete;
  void operator=(const vtkLumenEndoscopeStyle&) = delete;
};

#endif
