<?xml version="1.0"?>
<data>
    <robot name='broken'>
        <Mass mass='1.0'/>
        <ContactPoint name='contact_1'>
            <friction mu='0.5'/>
            <rotation phi='0' theta='0' psi='0' />
        </ContactPoint>
    </robot>
</data>
