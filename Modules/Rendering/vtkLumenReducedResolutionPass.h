// vtkLumenReducedResolutionPass: draws a renderer at 1/Factor of its width and height into a
// framebuffer object and scales the picture up to the renderer's viewport (linear filtering).
// Inside the lumen the wide-angle view fills the whole window with wall, and a software
// rasteriser (Mesa's llvmpipe) spends most of a frame filling those pixels: while the camera
// moves, a quarter of the pixels (Factor 2) is what keeps the fly-through fluid. When the camera
// stops, the viewer removes the pass again (lumen::rendering::SetMoving) and the renderer draws
// its full-detail picture, as vtkLODProp3D does between interactive and still renders.
//
// The delegate is a vtkRenderStepsPass (camera, lights, opaque, translucent, volumes, overlays)
// unless another is set. The renderer's depth buffer is not written (only the colour is scaled
// up), so nothing drawn after this renderer should depend on it.
#ifndef vtkLumenReducedResolutionPass_h
#define vtkLumenReducedResolutionPass_h

#include <vtkImageProcessingPass.h>

class vtkOpenGLFramebufferObject;
class vtkRenderer;

class vtkLumenReducedResolutionPass : public vtkImageProcessingPass
{
public:
  static vtkLumenReducedResolutionPass* New();
  vtkTypeMacro(vtkLumenReducedResolutionPass, vtkImageProcessingPass);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The divisor of the width and height the delegate draws at. Default 2, range [1, 8].
  vtkSetClampMacro(Factor, int, 1, 8);
  vtkGetMacro(Factor, int);
  ///@}

  void Render(const vtkRenderState* s) override;
  void ReleaseGraphicsResources(vtkWindow* w) override;

protected:
  vtkLumenReducedResolutionPass();
  ~vtkLumenReducedResolutionPass() override;

  int Factor = 2;
  vtkOpenGLFramebufferObject* Framebuffer = nullptr;
  int FramebufferSize[2] = { 0, 0 };

private:
  vtkLumenReducedResolutionPass(const vtkLumenReducedResolutionPass&) = delete;
  void operator=(const vtkLumenReducedResolutionPass&) = delete;
};

namespace lumen
{
namespace rendering
{

/// While `moving`, `renderer` draws through a vtkLumenReducedResolutionPass of `factor` ([1, 8]);
/// otherwise with its own passes, in full detail (the pass is removed, so a still picture is
/// exactly what it would be without this). A renderer with a pass of another kind keeps it.
void SetMoving(vtkRenderer* renderer, bool moving, int factor = 2);

/// True while `renderer` draws through a vtkLumenReducedResolutionPass.
bool IsMoving(vtkRenderer* renderer);

} // namespace rendering
} // namespace lumen

#endif
